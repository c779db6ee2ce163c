# Configure-time guard (issue 10): every library a dependency names must resolve to a file now,
# not at link time. pkg_check_modules(IMPORTED_TARGET) leaves a library it cannot find as a bare
# name ("lapack"), which configures fine and fails much later as "ld: cannot find -llapack";
# a CMake package config can name a library file that a missing -dev package should provide.
# Both functions stop the configure with the library and the Debian package that provides it.

# Debian 12 packages that provide the development link (lib<name>.so or .a) of the libraries our
# dependencies name. Anything not listed gets a generic hint.
set(_acsroute_debian_package_of_lapack liblapack-dev)
set(_acsroute_debian_package_of_blas libblas-dev)
set(_acsroute_debian_package_of_dmumps_seq libmumps-seq-dev)
set(_acsroute_debian_package_of_mumps_common_seq libmumps-seq-dev)
set(_acsroute_debian_package_of_gfortran libgfortran-12-dev)
set(_acsroute_debian_package_of_quadmath libgcc-12-dev)
set(_acsroute_debian_package_of_ipopt coinor-libipopt-dev)
set(_acsroute_debian_package_of_crypto libssl-dev)
set(_acsroute_debian_package_of_nlopt libnlopt-dev)
set(_acsroute_debian_package_of_fmt libfmt-dev)
set(_acsroute_debian_package_of_gtest libgtest-dev)
set(_acsroute_debian_package_of_gtest_main libgtest-dev)
set(_acsroute_debian_package_of_benchmark libbenchmark-dev)
set(_acsroute_debian_package_of_benchmark_main libbenchmark-dev)
set(_acsroute_debian_package_of_m libc6-dev)
set(_acsroute_debian_package_of_dl libc6-dev)
set(_acsroute_debian_package_of_pthread libc6-dev)

# _acsroute_hint_for(<out-var> <library name or file>): "install the Debian package X" text.
function(_acsroute_hint_for out lib)
  get_filename_component(name "${lib}" NAME)
  string(REGEX REPLACE "^lib" "" name "${name}")
  string(REGEX REPLACE "\\.(so|a)(\\..*)?$" "" name "${name}")
  if(DEFINED _acsroute_debian_package_of_${name})
    set(${out} "install the Debian package ${_acsroute_debian_package_of_${name}}" PARENT_SCOPE)
  else()
    set(${out} "install the Debian package that provides lib${name}.so (usually lib${name}-dev; \
`apt-file search lib${name}.so` tells)" PARENT_SCOPE)
  endif()
endfunction()

# acsroute_require_pkg_libraries(<prefix> <module>): after pkg_check_modules(<prefix> ... <module>),
# fails the configure unless every -l<name> of the module's Libs resolved to a library file
# (<prefix>_LINK_LIBRARIES holds full paths for the ones found and bare names for the others).
function(acsroute_require_pkg_libraries prefix module)
  set(problems "")
  foreach(item IN LISTS ${prefix}_LINK_LIBRARIES)
    if(item MATCHES "^-")  # a linker flag such as -pthread, not a library
      continue()
    endif()
    if(IS_ABSOLUTE "${item}" AND EXISTS "${item}")
      continue()
    endif()
    _acsroute_hint_for(hint "${item}")
    string(APPEND problems "\n  -l${item}: no lib${item}.so or lib${item}.a found; ${hint}")
  endforeach()
  if(problems)
    message(FATAL_ERROR "pkg-config module '${module}' names libraries that this machine cannot "
            "link (the build would fail with 'ld: cannot find'):${problems}\n"
            "scripts/install-deps.sh installs every package the build needs.")
  endif()
endfunction()

# Appends the imported location property <prop> of <target> to the list <out> when it is set.
macro(_acsroute_append_location out target prop)
  get_target_property(_acsroute_location "${target}" ${prop})
  if(_acsroute_location)
    list(APPEND ${out} "${_acsroute_location}")
  endif()
endmacro()

# acsroute_require_target_files(<target>...): fails the configure unless every file an imported
# target (and the imported targets it links, recursively) names exists, and every bare library
# name it links can be found.
function(acsroute_require_target_files)
  set(problems "")
  set(queue ${ARGN})
  set(seen "")
  while(queue)
    list(POP_FRONT queue target)
    if(target IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${target}")
    if(NOT TARGET "${target}")
      continue()
    endif()
    get_target_property(imported "${target}" IMPORTED)
    if(NOT imported)
      continue()
    endif()
    get_target_property(type "${target}" TYPE)
    set(files "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(configs "${target}" IMPORTED_CONFIGURATIONS)
      _acsroute_append_location(files "${target}" IMPORTED_LOCATION)
      if(configs)
        foreach(config IN LISTS configs)
          string(TOUPPER "${config}" config)
          _acsroute_append_location(files "${target}" IMPORTED_LOCATION_${config})
        endforeach()
      endif()
    endif()
    foreach(file IN LISTS files)
      if(NOT EXISTS "${file}")
        _acsroute_hint_for(hint "${file}")
        string(APPEND problems "\n  ${target}: ${file} does not exist; ${hint}")
      endif()
    endforeach()
    get_target_property(links "${target}" INTERFACE_LINK_LIBRARIES)
    if(NOT links)
      continue()
    endif()
    foreach(link IN LISTS links)
      if(link MATCHES "^\\$<" OR link MATCHES "^-")  # generator expression or linker flag
        continue()
      elseif(link MATCHES "::" OR TARGET "${link}")
        list(APPEND queue "${link}")
      elseif(IS_ABSOLUTE "${link}")
        if(NOT EXISTS "${link}")
          _acsroute_hint_for(hint "${link}")
          string(APPEND problems "\n  ${target} links ${link}, which does not exist; ${hint}")
        endif()
      else()
        string(MAKE_C_IDENTIFIER "${link}" var)
        find_library(ACSROUTE_GUARD_LIB_${var} NAMES "${link}")
        if(NOT ACSROUTE_GUARD_LIB_${var})
          _acsroute_hint_for(hint "${link}")
          string(APPEND problems "\n  ${target} links -l${link}, which cannot be found; ${hint}")
        endif()
      endif()
    endforeach()
  endwhile()
  if(problems)
    message(FATAL_ERROR "Dependencies name library files this machine does not have (the build "
            "would fail at link time):${problems}\n"
            "scripts/install-deps.sh installs every package the build needs.")
  endif()
endfunction()

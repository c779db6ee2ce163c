# CTest driver (cmake -P) for the configure-time dependency guard (issue 10). Configures
# tests/cmake/dependency_guard with GUARD_CASE and checks the outcome:
#   *_missing cases must fail, naming the missing library and a Debian package to install;
#   *_present cases must configure.
# Inputs: -DACSROUTE_SOURCE_DIR=... -DWORK_DIR=... -DGUARD_CASE=...
set(project_dir "${ACSROUTE_SOURCE_DIR}/tests/cmake/dependency_guard")
set(build_dir "${WORK_DIR}/${GUARD_CASE}")
file(REMOVE_RECURSE "${build_dir}")
set(ENV{PKG_CONFIG_PATH} "${project_dir}/pkgconfig")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${project_dir}" -B "${build_dir}"
          "-DACSROUTE_SOURCE_DIR=${ACSROUTE_SOURCE_DIR}" "-DGUARD_CASE=${GUARD_CASE}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(log "${out}${err}")
string(REGEX REPLACE "[ \t\r\n]+" " " flat "${log}")  # CMake wraps long messages
if(GUARD_CASE MATCHES "_missing$")
  if(rc EQUAL 0)
    message(FATAL_ERROR "configure passed but must fail on a missing library:\n${log}")
  endif()
  if(GUARD_CASE STREQUAL "pkg_missing")
    set(expected "acsroute-guard-missing" "-lacsroute_no_such_library"
                 "libacsroute_no_such_library-dev" "scripts/install-deps.sh")
  else()
    set(expected "no-such-dir/libfmt.so does not exist" "install the Debian package libfmt-dev"
                 "links -lacsroute_no_such_library" "scripts/install-deps.sh")
  endif()
  foreach(fragment IN LISTS expected)
    string(FIND "${flat}" "${fragment}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "the guard's message lacks '${fragment}':\n${log}")
    endif()
  endforeach()
  # -lm resolves: it must not be reported.
  string(FIND "${flat}" " -lm:" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the guard reports -lm, which resolves:\n${log}")
  endif()
else()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configure failed but every library resolves:\n${log}")
  endif()
endif()
file(REMOVE_RECURSE "${build_dir}")

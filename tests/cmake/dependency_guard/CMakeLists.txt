# A tiny project that runs cmake/DependencyGuard.cmake on fake pkg-config modules and a fake
# imported target (tests/cmake/dependency_guard.cmake drives it). GUARD_CASE selects the case.
cmake_minimum_required(VERSION 3.25)
project(acsroute_dependency_guard_test LANGUAGES CXX)
include(${ACSROUTE_SOURCE_DIR}/cmake/DependencyGuard.cmake)
find_package(PkgConfig REQUIRED)
if(GUARD_CASE STREQUAL "pkg_missing")
  # Names -lacsroute_no_such_library (no machine has it) beside -lm (always there).
  pkg_check_modules(FAKE REQUIRED IMPORTED_TARGET acsroute-guard-missing)
  acsroute_require_pkg_libraries(FAKE acsroute-guard-missing)
elseif(GUARD_CASE STREQUAL "pkg_present")
  pkg_check_modules(FAKE REQUIRED IMPORTED_TARGET acsroute-guard-present)
  acsroute_require_pkg_libraries(FAKE acsroute-guard-present)
elseif(GUARD_CASE STREQUAL "target_missing")
  add_library(Fake::lib SHARED IMPORTED)
  set_target_properties(Fake::lib PROPERTIES
    IMPORTED_LOCATION "${CMAKE_CURRENT_BINARY_DIR}/no-such-dir/libfmt.so"
    INTERFACE_LINK_LIBRARIES "acsroute_no_such_library")
  acsroute_require_target_files(Fake::lib)
elseif(GUARD_CASE STREQUAL "target_present")
  add_library(Fake::lib INTERFACE IMPORTED)
  set_target_properties(Fake::lib PROPERTIES INTERFACE_LINK_LIBRARIES "m")
  acsroute_require_target_files(Fake::lib)
else()
  message(FATAL_ERROR "unknown GUARD_CASE '${GUARD_CASE}'")
endif()

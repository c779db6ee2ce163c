cmake_minimum_required(VERSION 3.25)
project(acsroute VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ACSROUTE_WERROR "Treat warnings as errors" ON)
option(ACSROUTE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ACSROUTE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ACSROUTE_BUILD_BENCH "Build the Google Benchmark benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
# Parallel batch runs and gain tables (docs/batch.md): GCC's libgomp, part of the toolchain.
find_package(OpenMP REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

set(ACSROUTE_WARNINGS -Wall -Wextra -Wpedantic)
if(ACSROUTE_WERROR)
  list(APPEND ACSROUTE_WARNINGS -Werror)
endif()
if(ACSROUTE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 reports -Wmaybe-uninitialized false positives inside libstdc++'s std::regex when the
  # sanitizers instrument -O1 code (the Release build, which sees the same code, is clean).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# Core library: every module except the CLI front end. Sources are globbed so that a new module
# needs no edit here; CONFIGURE_DEPENDS re-globs on every build.
file(GLOB ACSROUTE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(acsroute_core STATIC ${ACSROUTE_SOURCES})
target_include_directories(acsroute_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(acsroute_core PRIVATE ${ACSROUTE_WARNINGS})
# Ipopt's headers trigger -Wpedantic/-Wunused warnings of their own: include them as system headers.
target_link_libraries(acsroute_core PUBLIC Eigen3::Eigen NLopt::nlopt nlohmann_json::nlohmann_json
                                           fmt::fmt PkgConfig::IPOPT)
# OpenMP for the candidate loops only: Eigen's own OpenMP parallelism stays off (fixed-size maths,
# and results must not depend on the thread count).
target_link_libraries(acsroute_core PRIVATE OpenMP::OpenMP_CXX)
target_compile_definitions(acsroute_core PRIVATE EIGEN_DONT_PARALLELIZE)
target_compile_definitions(acsroute_core PUBLIC ACSROUTE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

file(GLOB ACSROUTE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(acsroute ${ACSROUTE_CLI_SOURCES})
target_compile_options(acsroute PRIVATE ${ACSROUTE_WARNINGS})
target_link_libraries(acsroute PRIVATE acsroute_core CLI11::CLI11)

if(ACSROUTE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB ACSROUTE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(acsroute_tests ${ACSROUTE_TEST_SOURCES})
  target_compile_options(acsroute_tests PRIVATE ${ACSROUTE_WARNINGS})
  target_link_libraries(acsroute_tests PRIVATE acsroute_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(acsroute_tests PRIVATE
    ACSROUTE_CLI_PATH="$<TARGET_FILE:acsroute>")
  add_dependencies(acsroute_tests acsroute)
  gtest_discover_tests(acsroute_tests WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60)
endif()

if(ACSROUTE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB ACSROUTE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(acsroute_bench ${ACSROUTE_BENCH_SOURCES})
  target_compile_options(acsroute_bench PRIVATE ${ACSROUTE_WARNINGS})
  target_link_libraries(acsroute_bench PRIVATE acsroute_core benchmark::benchmark benchmark::benchmark_main)
endif()

# libFuzzer harnesses (issue 12; fuzz/README.md). Built only with -DACSROUTE_FUZZ=ON (clang):
# every library of the build is then compiled with -fsanitize=fuzzer-no-link
# (cmake/Sanitizers.cmake) and the harnesses link libFuzzer's main with -fsanitize=fuzzer.
# scripts/fuzz.sh builds and runs them.
set(ACSROUTE_FUZZ_HARNESSES scenario geojson route_set sweep)
# The CLI harness needs the app's construction apart from main() (src/cli/app.{hpp,cpp}).
if(EXISTS ${PROJECT_SOURCE_DIR}/src/cli/app.cpp)
  list(APPEND ACSROUTE_FUZZ_HARNESSES cli)
endif()
foreach(h IN LISTS ACSROUTE_FUZZ_HARNESSES)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_compile_options(fuzz_${h} PRIVATE ${ACSROUTE_WARNINGS})
  target_link_libraries(fuzz_${h} PRIVATE acsroute_all)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${h} PRIVATE ACSROUTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
if(TARGET fuzz_cli)
  # The CLI's sources without main(): the commands are linked (BuildApp binds their options) but
  # the harness never runs one.
  set(_cli_sources ${ACSROUTE_CLI_SOURCES})
  list(FILTER _cli_sources EXCLUDE REGEX "/main\\.cpp$")
  target_sources(fuzz_cli PRIVATE ${_cli_sources})
  target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
  target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11)
endif()
set(ACSROUTE_FUZZ_HARNESSES "${ACSROUTE_FUZZ_HARNESSES}" CACHE INTERNAL "the harnesses of fuzz/")

# Every seed (shipped inputs, the malformed corpus, the fixed crashers) run once through each
# harness: a regression test of the suite, in this build only (a few seconds).
foreach(h IN LISTS ACSROUTE_FUZZ_HARNESSES)
  add_test(NAME Fuzz.${h}.Seeds
           COMMAND bash -c "set -o pipefail; bash '${CMAKE_CURRENT_SOURCE_DIR}/seeds.sh' ${h} | xargs -r -d '\\n' '$<TARGET_FILE:fuzz_${h}>' -rss_limit_mb=2048 -timeout=10")
endforeach()

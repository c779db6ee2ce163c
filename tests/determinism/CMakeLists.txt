# Determinism (issue 12, scripts/determinism.sh): the JSON canonicaliser, and the same-compiler
# half of the check as a test (1 vs 2 threads); scripts/test.sh compares the GCC and clang builds.
add_executable(acsroute_json_canon json_canon.cpp)
target_compile_options(acsroute_json_canon PRIVATE ${ACSROUTE_WARNINGS})
target_link_libraries(acsroute_json_canon PRIVATE nlohmann_json::nlohmann_json)
add_test(NAME Determinism.OneAndTwoThreadsAgree
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/determinism.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Determinism.OneAndTwoThreadsAgree PROPERTIES RESOURCE_LOCK acsroute_determinism)

# The Cesium browser test (scripts/cesium-test.sh, docs/czml.md): the tool's own values at chosen
# times, computed from the library's data (not from a CZML file), for the page to compare
# Cesium's reading of the CZML output with. package.json and package-lock.json pin CesiumJS and
# the headless-browser driver that the script installs with npm.
add_executable(acsroute_czml_expected czml_expected.cpp)
target_compile_options(acsroute_czml_expected PRIVATE ${ACSROUTE_WARNINGS})
target_link_libraries(acsroute_czml_expected PRIVATE acsroute_all)

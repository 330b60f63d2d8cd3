# The report (issue 5 items 5–6). The demo run the tests look at is made once per build of
# the executable, in this build folder (report_fixture.hpp).
fingerforge_test_module(report FIRST "ReportCli.*" fingerforge_report fingerforge_design nlohmann_json::nlohmann_json PkgConfig::CAIRO)
set(_report_demo ${CMAKE_CURRENT_BINARY_DIR}/demo)
target_compile_definitions(report_tests PRIVATE
  FINGERFORGE_EXE_DEFAULT="$<TARGET_FILE:fingerforge_cli>"
  FINGERFORGE_REPORT_DEMO_DIR="${_report_demo}")
fingerforge_have_definitions(report_tests)
if(NOT FINGERFORGE_HAVE_OCCT)
  return()  # the demo parts are generated with OpenCASCADE; the demo tests skip themselves
endif()

# The demo's report for the browser test, made by the gtest that every other demo test shares.
add_test(NAME report_demo_fixture COMMAND report_tests --gtest_filter=ReportDemo.Generate)
set_tests_properties(report_demo_fixture PROPERTIES FIXTURES_SETUP report_demo TIMEOUT 900)

# The browser test: Debian's chromium driven headless by playwright-core (npm). The scripts
# and the lock file are copied here and `npm ci` runs here when node_modules is missing or
# older than the lock file, so the source tree stays clean.
set(_browser ${CMAKE_CURRENT_BINARY_DIR}/browser)
foreach(_f package.json package-lock.json check_report.mjs self_test.mjs)
  configure_file(browser/${_f} ${_browser}/${_f} COPYONLY)
endforeach()
find_program(FINGERFORGE_NODE node)
find_program(FINGERFORGE_NPM npm)
if(NOT FINGERFORGE_NODE)
  set(FINGERFORGE_NODE node)  # the test fails naming it; scripts/install-deps.sh test installs it
endif()
if(NOT FINGERFORGE_NPM)
  set(FINGERFORGE_NPM npm)
endif()
add_test(NAME report_browser_npm_ci
         COMMAND ${CMAKE_COMMAND} -DDIR=${_browser} -DNPM=${FINGERFORGE_NPM} -P ${CMAKE_CURRENT_SOURCE_DIR}/browser/npm_ci.cmake)
set_tests_properties(report_browser_npm_ci PROPERTIES FIXTURES_SETUP report_browser_deps TIMEOUT 600)
add_test(NAME report_browser
         COMMAND ${FINGERFORGE_NODE} ${_browser}/check_report.mjs ${_report_demo}/report.html ${_browser}/report-screenshot.png)
set_tests_properties(report_browser PROPERTIES FIXTURES_REQUIRED "report_demo;report_browser_deps" TIMEOUT 600)
add_test(NAME report_browser_self_test COMMAND ${FINGERFORGE_NODE} ${_browser}/self_test.mjs ${_browser}/self-test)
set_tests_properties(report_browser_self_test PROPERTIES FIXTURES_REQUIRED report_browser_deps TIMEOUT 600)

percept_add_test(test_view SOURCES ViewServerTest.cpp LIBS percept::view nlohmann_json::nlohmann_json)
# The viewer in a real browser: headless Chromium driven by playwright-core (web/tests). It
# skips (exit 77) without Chromium or playwright-core. Its screenshots go to the build folder (a test
# leaves the source tree as it was); copy them to docs/images/ to refresh the viewer's page.
find_program(PERCEPT_NODE_EXE node)
if(PERCEPT_NODE_EXE)
  add_test(NAME viewer.browser
           COMMAND ${PERCEPT_NODE_EXE} ${PROJECT_SOURCE_DIR}/web/tests/viewer-test.mjs --percept $<TARGET_FILE:percept>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/viewer-test --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
  set_tests_properties(viewer.browser PROPERTIES LABELS unit RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "percept: node not found, the viewer's browser test is not registered")
endif()

percept_add_test(test_apps SOURCES CliTest.cpp CalibrateCliTest.cpp NetworkCliTest.cpp LIBS percept::nn percept::io nlohmann_json::nlohmann_json)
target_compile_definitions(test_apps PRIVATE PERCEPT_EXE="$<TARGET_FILE:percept>")
add_dependencies(test_apps percept)

percept_add_test(test_apps SOURCES CliTest.cpp CalibrateCliTest.cpp NetworkCliTest.cpp LIBS percept::nn percept::io nlohmann_json::nlohmann_json)
target_compile_definitions(test_apps PRIVATE PERCEPT_EXE="$<TARGET_FILE:percept>")
add_dependencies(test_apps percept)
target_compile_definitions(test_apps PRIVATE PERCEPT_UDP_LISTENER="$<TARGET_FILE:percept-udp-listener>"
                                             PERCEPT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_apps percept-udp-listener)

percept_add_test(test_apps SOURCES CliTest.cpp CalibrateCliTest.cpp LIBS percept::nn percept::io nlohmann_json::nlohmann_json)
target_compile_definitions(test_apps PRIVATE PERCEPT_EXE="$<TARGET_FILE:percept>")
add_dependencies(test_apps percept)
# Master and nodes as processes in real time: alone, so that no other test slows one node.
percept_add_test(test_network_cli SERIAL SOURCES NetworkCliTest.cpp LIBS percept::io nlohmann_json::nlohmann_json)
target_compile_definitions(test_network_cli PRIVATE PERCEPT_EXE="$<TARGET_FILE:percept>"
                                                    PERCEPT_UDP_LISTENER="$<TARGET_FILE:percept-udp-listener>"
                                                    PERCEPT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_network_cli percept percept-udp-listener)

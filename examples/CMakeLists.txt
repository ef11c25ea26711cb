# Clients of percept's streams: they use nothing of percept (docs/network.md).
add_executable(percept-udp-listener udp_listener.cpp)
target_link_libraries(percept-udp-listener PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(percept-udp-listener PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

percept_add_test(test_net SOURCES NetTest.cpp ClockSyncTest.cpp LIBS percept::net CycloneDDS::ddsc nlohmann_json::nlohmann_json)
target_include_directories(test_net PRIVATE ${PROJECT_BINARY_DIR}/src/percept/net/idl)

percept_add_test(test_nn SOURCES NetworkTest.cpp LIBS percept::nn nlohmann_json::nlohmann_json)

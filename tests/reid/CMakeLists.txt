percept_add_test(test_reid
  SOURCES FaceEmbedderTest.cpp
  LIBS percept::reid percept::nn percept::io nlohmann_json::nlohmann_json)

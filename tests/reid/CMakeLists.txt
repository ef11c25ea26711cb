percept_add_test(test_reid
  SOURCES FaceEmbedderTest.cpp FaceFinderTest.cpp FaceIdentifierTest.cpp GalleryTest.cpp HeadRegionTest.cpp SimulatedFacesTest.cpp SsdFaceDetectorTest.cpp
  LIBS percept::reid percept::eval percept::nn percept::io percept::pose nlohmann_json::nlohmann_json SQLite::SQLite3)

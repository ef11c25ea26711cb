percept_add_module(reid
  SOURCES FaceEmbedder.cpp FaceFinder.cpp SkewNormal.cpp FaceIdentifier.cpp Gallery.cpp HeadRegion.cpp SimulatedFaces.cpp SsdFaceDetector.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS percept::nn opencv_core opencv_dnn dlib::dlib nlohmann_json::nlohmann_json SQLite::SQLite3)

percept_add_module(reid
  SOURCES FaceEmbedder.cpp FaceFinder.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS percept::nn opencv_core opencv_dnn dlib::dlib)

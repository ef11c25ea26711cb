percept_add_module(reid
  SOURCES FaceEmbedder.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS percept::nn opencv_core opencv_dnn)

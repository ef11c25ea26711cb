percept_add_module(pose
  SOURCES PoseNet.cpp
  PUBLIC_DEPS percept::core percept::nn
  PRIVATE_DEPS opencv_core opencv_imgproc)

percept_add_module(pose
  SOURCES PoseNet.cpp MoveNet.cpp OpenPose.cpp Oracle.cpp Lifting.cpp Triangulation.cpp Draw.cpp
  PUBLIC_DEPS percept::core percept::nn
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_dnn)

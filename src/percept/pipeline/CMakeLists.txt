percept_add_module(pipeline
  SOURCES PipelineConfig.cpp CameraNode.cpp Master.cpp Pipeline.cpp Pictures.cpp FaceReid.cpp
  PUBLIC_DEPS percept::core percept::pose percept::track percept::io percept::detect percept::fall percept::reid percept::fusion
  PRIVATE_DEPS yaml-cpp Threads::Threads opencv_core opencv_imgproc)

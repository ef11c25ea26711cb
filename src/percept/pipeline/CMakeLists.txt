percept_add_module(pipeline
  SOURCES PipelineConfig.cpp CameraNode.cpp Master.cpp Pipeline.cpp
  PUBLIC_DEPS percept::core percept::pose percept::track percept::io percept::sim
  PRIVATE_DEPS yaml-cpp Threads::Threads)

percept_add_module(fall
  SOURCES Features.cpp FallModel.cpp FallDetector.cpp Baseline.cpp MapVerifier.cpp MultiViewValidator.cpp FallPipeline.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS opencv_core opencv_ml ${PCL_FALL_LIBRARIES} Threads::Threads)
target_include_directories(percept_fall SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(percept_fall PRIVATE ${PCL_DEFINITIONS})

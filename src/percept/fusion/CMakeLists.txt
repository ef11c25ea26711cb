percept_add_module(fusion
  SOURCES BodyParts.cpp BodyPartForest.cpp FrontalView.cpp Icp.cpp Joints.cpp DepthSkeleton.cpp Draw.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS ${PCL_FALL_LIBRARIES} opencv_core opencv_imgproc Threads::Threads)
target_include_directories(percept_fusion SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(percept_fusion PRIVATE ${PCL_DEFINITIONS})

percept_add_module(train
  SOURCES PersonTraining.cpp FallData.cpp FallTraining.cpp BodyPartTraining.cpp
  PUBLIC_DEPS percept::core percept::sim percept::detect percept::fall percept::fusion
  PRIVATE_DEPS percept::cloud percept::io opencv_core opencv_imgproc opencv_imgcodecs)

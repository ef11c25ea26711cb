percept_add_module(train
  SOURCES PersonTraining.cpp FallData.cpp FallTraining.cpp
  PUBLIC_DEPS percept::core percept::sim percept::detect percept::fall
  PRIVATE_DEPS percept::cloud percept::io)

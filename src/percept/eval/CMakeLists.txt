percept_add_module(eval
  SOURCES Metrics.cpp Experiment.cpp PeopleExperiment.cpp FallExperiment.cpp
  PUBLIC_DEPS percept::core percept::track percept::pipeline percept::sim)

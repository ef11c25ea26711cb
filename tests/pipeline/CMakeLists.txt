percept_add_test(test_pipeline
  SOURCES PipelineConfigTest.cpp MasterTest.cpp PipelineTest.cpp MetricsTest.cpp
  LIBS percept::eval percept::pipeline percept::sim percept::track percept::pose)

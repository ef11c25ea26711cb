percept_add_test(test_pipeline
  SOURCES PipelineConfigTest.cpp MasterTest.cpp PipelineTest.cpp MetricsTest.cpp ShelfTest.cpp Keypoints2DTest.cpp
          PersonWindowsTest.cpp PicturesTest.cpp
  LIBS percept::eval percept::pipeline percept::sim percept::track percept::pose percept::detect_pcl)

# 30 simulated minutes through the master, resident memory sampled: ctest -L long.
add_executable(test_pipeline_long MemoryTest.cpp)
target_link_libraries(test_pipeline_long PRIVATE percept_test_support GTest::gtest_main percept::pipeline)
target_compile_options(test_pipeline_long PRIVATE ${PERCEPT_WARNINGS})
gtest_discover_tests(test_pipeline_long DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 900)

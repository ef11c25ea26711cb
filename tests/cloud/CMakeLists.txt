percept_add_test(test_cloud SOURCES CloudTest.cpp LIBS percept::cloud percept::sim)

# Real data against PCL's plane segmentation.
find_package(PCL 1.10 QUIET COMPONENTS common segmentation)
if(PCL_FOUND)
  percept_add_test(test_cloud_pcl SOURCES RealCloudTest.cpp LIBS percept::cloud percept::io ${PCL_LIBRARIES})
  target_include_directories(test_cloud_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(test_cloud_pcl PRIVATE ${PCL_DEFINITIONS})
endif()

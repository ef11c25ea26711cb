percept_add_test(test_io
  SOURCES
    CalibrationTest.cpp
    CalibrationFormatsTest.cpp
    ConfigSchemaTest.cpp
    ImportTest.cpp
    LimitsTest.cpp
    ImageIoTest.cpp
    LiveSourceTest.cpp
    TrackStreamTest.cpp
    OccupancyMapIoTest.cpp
    PointCloudIoTest.cpp
    RealDataTest.cpp
    RecordingTest.cpp
  LIBS percept::io opencv_core opencv_imgcodecs opencv_videoio yaml-cpp)

# Compatibility with the Point Cloud Library's own PCD reader and writer.
find_package(PCL 1.10 QUIET COMPONENTS common io)
if(PCL_FOUND)
  percept_add_test(test_io_pcl SOURCES PclCompatTest.cpp LIBS percept::io ${PCL_LIBRARIES})
  target_include_directories(test_io_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(test_io_pcl PRIVATE ${PCL_DEFINITIONS})
else()
  message(STATUS "percept: PCL not found, the PCD compatibility test is not built")
endif()

# ROS 1 bags in: the test writes its bags with Debian's own rosbag library.
if(PERCEPT_ROSBAG_ENABLED)
  percept_add_test(test_io_rosbag SOURCES RosbagImportTest.cpp RosbagTestBags.cpp LIBS percept::io ${PERCEPT_ROSBAG_LIBRARIES})
  target_include_directories(test_io_rosbag SYSTEM PRIVATE ${PERCEPT_ROSBAG_INCLUDE_DIRS})
  set_source_files_properties(RosbagTestBags.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")
else()
  message(STATUS "percept: the ROS bag library was not found, the rosbag import test is not built")
endif()

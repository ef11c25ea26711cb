percept_add_module(io
  SOURCES
    Calibration.cpp
    CalibrationFormats.cpp
    CalibrationOpenCv.cpp
    GroundTruthIo.cpp
    ImageIo.cpp
    Import.cpp
    OpenNI2Source.cpp
    OccupancyMapIo.cpp
    Pcd.cpp
    Preview.cpp
    TrackStream.cpp
    Ply.cpp
    RecordingReader.cpp
    RecordingWriter.cpp
    RosbagImport.cpp
    Versions.cpp
    internal/ConfigSchema.cpp
    internal/Csv.cpp
    internal/Decode.cpp
    internal/Png.cpp
    internal/Yaml.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS PNG::PNG JPEG::JPEG opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio yaml-cpp nlohmann_json::nlohmann_json)
set_source_files_properties(Versions.cpp PROPERTIES
  COMPILE_DEFINITIONS "PERCEPT_YAML_CPP_VERSION=\"${yaml-cpp_VERSION}\"")

# Live capture through OpenNI2 (PERCEPT_WITH_OPENNI2: AUTO finds libopenni2-dev).
if(PERCEPT_OPENNI2_ENABLED)
  target_include_directories(percept_io SYSTEM PRIVATE ${PERCEPT_OPENNI2_INCLUDE_DIR})
  target_link_libraries(percept_io PRIVATE ${PERCEPT_OPENNI2_LIBRARY})
  set_source_files_properties(OpenNI2Source.cpp PROPERTIES COMPILE_DEFINITIONS PERCEPT_WITH_OPENNI2=1)
else()
  set_source_files_properties(OpenNI2Source.cpp PROPERTIES COMPILE_DEFINITIONS PERCEPT_WITH_OPENNI2=0)
endif()

# ROS 1 bags in (PERCEPT_WITH_ROSBAG: AUTO finds Debian's librosbag-storage-dev).
if(PERCEPT_ROSBAG_ENABLED)
  # ROS 1's message headers are C++17 (they rebind std::allocator<void>): the one file that
  # includes them is compiled so, behind a header of standard types.
  target_sources(percept_io PRIVATE internal/RosbagReader.cpp)
  set_source_files_properties(internal/RosbagReader.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")
  target_include_directories(percept_io SYSTEM PRIVATE ${PERCEPT_ROSBAG_INCLUDE_DIRS})
  target_link_libraries(percept_io PRIVATE ${PERCEPT_ROSBAG_LIBRARIES})
  set_source_files_properties(RosbagImport.cpp PROPERTIES COMPILE_DEFINITIONS PERCEPT_WITH_ROSBAG=1)
else()
  set_source_files_properties(RosbagImport.cpp PROPERTIES COMPILE_DEFINITIONS PERCEPT_WITH_ROSBAG=0)
endif()

percept_add_module(io
  SOURCES
    Calibration.cpp
    GroundTruthIo.cpp
    ImageIo.cpp
    OccupancyMapIo.cpp
    Pcd.cpp
    Preview.cpp
    Ply.cpp
    RecordingReader.cpp
    RecordingWriter.cpp
    Versions.cpp
    internal/Csv.cpp
    internal/Png.cpp
    internal/Yaml.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS PNG::PNG opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)
set_source_files_properties(Versions.cpp PROPERTIES
  COMPILE_DEFINITIONS "PERCEPT_YAML_CPP_VERSION=\"${yaml-cpp_VERSION}\"")

add_executable(percept
  Main.cpp
  InfoCommand.cpp
  ConfigCommand.cpp
  RecordingCommand.cpp
  SimCommand.cpp
  CloudCommand.cpp
  RecordCommand.cpp
  PoseCommand.cpp
  EvalCommand.cpp
  SkeletonCommand.cpp
  Job.cpp
  JobCommands.cpp
  DetectCommand.cpp
  TrainCommand.cpp
  FallCommand.cpp
  FacesCommand.cpp
  CalibrateCommand.cpp
  NetworkCommands.cpp
  View.cpp
  Paths.cpp
  Validators.cpp)
target_link_libraries(percept PRIVATE percept::calib percept::net percept::view percept::eval percept::reid percept::pipeline percept::detect_pcl percept::detect percept::pose percept::nn percept::sim percept::cloud percept::io percept::core CLI11::CLI11
  opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
target_compile_options(percept PRIVATE ${PERCEPT_WARNINGS})
set_target_properties(percept PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

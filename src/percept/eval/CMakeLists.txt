percept_add_module(eval
  SOURCES Metrics.cpp SimSource.cpp Experiment.cpp PeopleExperiment.cpp FallExperiment.cpp Shelf.cpp Keypoints2D.cpp PersonWindows.cpp Faces.cpp Reid.cpp DepthSkeletonExperiment.cpp
  PUBLIC_DEPS percept::core percept::track percept::pipeline percept::sim percept::train percept::reid
  PRIVATE_DEPS percept::io percept::detect percept::cloud percept::fusion nlohmann_json::nlohmann_json dlib::dlib)

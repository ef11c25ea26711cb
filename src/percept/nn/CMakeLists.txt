percept_add_module(nn
  SOURCES Network.cpp TfjsGraph.cpp ModelPath.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS opencv_core opencv_dnn nlohmann_json::nlohmann_json)

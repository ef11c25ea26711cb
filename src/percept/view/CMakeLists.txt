# The live viewer's server (CivetWeb from Debian: libcivetweb-dev) and the messages it sends.
# Found by hand: Debian's civetweb CMake package refers to /usr/bin/civetweb (another package)
# and fails find_package when that is not installed.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
percept_add_module(view
  SOURCES ViewServer.cpp ViewState.cpp
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS ${CIVETWEB_LIBRARY} nlohmann_json::nlohmann_json)
target_include_directories(percept_view SYSTEM PRIVATE ${CIVETWEB_INCLUDE_DIR})

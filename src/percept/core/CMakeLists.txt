find_package(Git QUIET)
set(PERCEPT_GIT_DESCRIBE "unknown")
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE PERCEPT_GIT_DESCRIBE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT PERCEPT_GIT_DESCRIBE)
    set(PERCEPT_GIT_DESCRIBE "unknown")
  endif()
endif()
foreach(flag PERCEPT_CUDA_ENABLED PERCEPT_SANITIZE PERCEPT_OPENNI2_ENABLED)
  if(${flag})
    set(${flag}_BOOL true)
  else()
    set(${flag}_BOOL false)
  endif()
endforeach()
set(PERCEPT_CUDA_DESCRIPTION "")
if(PERCEPT_CUDA_ENABLED)
  set(PERCEPT_CUDA_DESCRIPTION
      "${CMAKE_CUDA_COMPILER_ID} ${CMAKE_CUDA_COMPILER_VERSION}, architectures ${CMAKE_CUDA_ARCHITECTURES}")
endif()
configure_file(BuildInfo.hpp.in ${PROJECT_BINARY_DIR}/generated/percept/core/BuildInfo.hpp @ONLY)

percept_add_module(core
  SOURCES
    BodyParts.cpp
    Camera.cpp
    Depth.cpp
    Error.cpp
    Files.cpp
    Intrinsics.cpp
    JointModel.cpp
    Log.cpp
    OccupancyGrid.cpp
    PointCloud.cpp
    Skeleton.cpp
    Trajectory.cpp
    Transform.cpp
  PUBLIC_DEPS Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS spdlog::spdlog)

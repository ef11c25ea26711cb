cmake_minimum_required(VERSION 3.25)

# ccache must be chosen before project() so that the compiler launcher applies to every target.
find_program(PERCEPT_CCACHE ccache)
if(PERCEPT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${PERCEPT_CCACHE}" CACHE STRING "compiler launcher")
  set(CMAKE_CUDA_COMPILER_LAUNCHER "${PERCEPT_CCACHE}" CACHE STRING "CUDA compiler launcher")
endif()

project(percept VERSION 0.1.0 DESCRIPTION "Real-time perception of humans from RGB-D camera networks"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(PerceptOptions)
include(PerceptDependencies)
include(PerceptModule)

add_subdirectory(src/percept)
add_subdirectory(apps)
add_subdirectory(examples)

if(PERCEPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PERCEPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PERCEPT_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

include(PerceptInstall)

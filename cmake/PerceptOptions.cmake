# Build options. Each one is reported by `percept info`.
include(CheckLanguage)

option(PERCEPT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PERCEPT_BUILD_BENCH "Build the benchmarks" OFF)
option(PERCEPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# PERCEPT_WITH_CUDA: AUTO (default) turns CUDA on when a working nvcc is found.
set(PERCEPT_WITH_CUDA AUTO CACHE STRING "Build the CUDA code paths: ON, OFF or AUTO")
set_property(CACHE PERCEPT_WITH_CUDA PROPERTY STRINGS AUTO ON OFF)
set(PERCEPT_CUDA_ENABLED OFF)
if(NOT PERCEPT_WITH_CUDA STREQUAL "OFF")
  if(NOT CMAKE_CUDA_COMPILER)
    find_program(PERCEPT_NVCC nvcc PATHS /usr/local/cuda/bin NO_CACHE)
    if(PERCEPT_NVCC)
      set(CMAKE_CUDA_COMPILER "${PERCEPT_NVCC}")
    endif()
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT CMAKE_CUDA_ARCHITECTURES)
      # Turing, Ampere, Ada, Hopper; Jetson Orin is 87. Override with -DCMAKE_CUDA_ARCHITECTURES.
      set(CMAKE_CUDA_ARCHITECTURES 75 86 87 89 90)
    endif()
    enable_language(CUDA)
    set(PERCEPT_CUDA_ENABLED ON)
  elseif(PERCEPT_WITH_CUDA STREQUAL "ON")
    message(FATAL_ERROR "PERCEPT_WITH_CUDA=ON but no CUDA compiler (nvcc) was found. "
                        "Install the CUDA toolkit or configure with -DPERCEPT_WITH_CUDA=OFF.")
  endif()
endif()
message(STATUS "percept: CUDA ${PERCEPT_CUDA_ENABLED}")

if(PERCEPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(cloud_sources CloudGenerator.cpp DepthFilter.cpp Registration.cpp)
if(PERCEPT_CUDA_ENABLED)
  list(APPEND cloud_sources CudaCloud.cu)
endif()
percept_add_module(cloud
  SOURCES ${cloud_sources}
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS Threads::Threads)
if(PERCEPT_CUDA_ENABLED)
  find_package(CUDAToolkit REQUIRED)
  target_link_libraries(percept_cloud PRIVATE CUDA::cudart)
  target_compile_definitions(percept_cloud PRIVATE PERCEPT_WITH_CUDA=1)
  set_target_properties(percept_cloud PROPERTIES CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON)
else()
  target_compile_definitions(percept_cloud PRIVATE PERCEPT_WITH_CUDA=0)
endif()

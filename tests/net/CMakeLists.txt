percept_add_test(test_net SOURCES NetTest.cpp ClockSyncTest.cpp LIBS percept::net CycloneDDS::ddsc nlohmann_json::nlohmann_json)
target_include_directories(test_net PRIVATE ${PROJECT_BINARY_DIR}/src/percept/net/idl)
# The load test's 30 s version: node processes in real time, alone.
percept_add_test(test_net_load SERIAL SOURCES NetLoadTest.cpp ${PROJECT_SOURCE_DIR}/bench/net/NetLoad.cpp
                 LIBS percept::net percept::view percept::pipeline percept::sim)
target_include_directories(test_net_load PRIVATE ${PROJECT_SOURCE_DIR}/bench/net ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(test_net_load PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Interoperability with eProsima Fast DDS (ROS 2's default middleware), when it is installed.
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
if(fastrtps_FOUND AND fastcdr_FOUND)
  percept_add_test(test_net_fastdds SOURCES FastDdsInteropTest.cpp LIBS percept::net fastrtps fastcdr)
else()
  message(STATUS "percept: Fast DDS (libfastrtps-dev) not found, the DDS interoperability test is not built")
endif()

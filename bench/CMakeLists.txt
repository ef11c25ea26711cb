# Benchmarks (Google Benchmark). Each compares with a baseline in the same run; the latest
# numbers and the machine they came from are in bench/README.md.
find_package(benchmark REQUIRED)

add_executable(bench_sim sim/SimBench.cpp)
target_link_libraries(bench_sim PRIVATE percept::sim percept::io benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_sim PRIVATE ${PERCEPT_WARNINGS})

find_package(PCL 1.10 QUIET COMPONENTS common)
find_package(OpenCV 4 QUIET COMPONENTS rgbd)
if(PCL_FOUND AND OpenCV_rgbd_FOUND)
  add_executable(bench_cloud cloud/CloudBench.cpp)
  target_link_libraries(bench_cloud PRIVATE percept::cloud percept::sim benchmark::benchmark opencv_rgbd ${PCL_LIBRARIES})
  target_include_directories(bench_cloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_cloud PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${PCL_DEFINITIONS})
else()
  message(STATUS "percept: bench_cloud needs PCL and OpenCV's rgbd module")
endif()

add_executable(bench_pose pose/PoseBench.cpp)
target_link_libraries(bench_pose PRIVATE percept::pose percept::io benchmark::benchmark)
target_compile_options(bench_pose PRIVATE ${PERCEPT_WARNINGS})

add_executable(bench_track track/TrackBench.cpp)
target_link_libraries(bench_track PRIVATE percept::pipeline percept::sim percept::track percept::nn benchmark::benchmark)
target_compile_definitions(bench_track PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_track PRIVATE ${PERCEPT_WARNINGS})

add_executable(bench_detect detect/DetectBench.cpp)
target_link_libraries(bench_detect PRIVATE percept::detect percept::detect_pcl percept::track percept::sim percept::nn percept::cloud benchmark::benchmark)
target_compile_definitions(bench_detect PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_detect PRIVATE ${PERCEPT_WARNINGS})

add_executable(bench_fall fall/FallBench.cpp)
target_link_libraries(bench_fall PRIVATE percept::fall percept::sim percept::nn percept::cloud benchmark::benchmark)
target_compile_definitions(bench_fall PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_fall PRIVATE ${PERCEPT_WARNINGS})

add_executable(bench_reid reid/ReidBench.cpp)
target_link_libraries(bench_reid PRIVATE percept::reid percept::io percept::nn benchmark::benchmark opencv_core)
target_compile_options(bench_reid PRIVATE ${PERCEPT_WARNINGS})
add_executable(bench_reid_identifier reid/IdentifierBench.cpp)
target_link_libraries(bench_reid_identifier PRIVATE percept::reid benchmark::benchmark)
target_compile_options(bench_reid_identifier PRIVATE ${PERCEPT_WARNINGS})

find_package(PCL 1.10 QUIET COMPONENTS common kdtree search registration)
add_executable(bench_fusion fusion/FusionBench.cpp)
target_link_libraries(bench_fusion PRIVATE percept::fusion percept::train percept::sim percept::nn benchmark::benchmark ${PCL_LIBRARIES})
target_include_directories(bench_fusion SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_fusion PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${PCL_DEFINITIONS})
# -Wno-array-bounds: GCC 12 warns inside PCL's registration templates (Eigen SSE loads), not in this file.
target_compile_options(bench_fusion PRIVATE ${PERCEPT_WARNINGS} -Wno-array-bounds)

add_executable(bench_calib calib/CalibBench.cpp)
target_link_libraries(bench_calib PRIVATE percept::calib percept::io benchmark::benchmark opencv_core opencv_calib3d opencv_imgproc)
target_compile_definitions(bench_calib PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_calib PRIVATE ${PERCEPT_WARNINGS})

add_executable(bench_net_load net/NetLoadMain.cpp net/NetLoad.cpp)
target_link_libraries(bench_net_load PRIVATE percept::net percept::view percept::pipeline percept::sim CLI11::CLI11)
target_include_directories(bench_net_load PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(bench_net_load PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_net_load PRIVATE ${PERCEPT_WARNINGS})

# The viewer's load: the master's latency with 0 and 100 pages connected, side by side.
add_executable(bench_view_load view/ViewLoadMain.cpp net/NetLoad.cpp)
target_link_libraries(bench_view_load PRIVATE percept::net percept::view percept::pipeline percept::sim CLI11::CLI11)
target_include_directories(bench_view_load PRIVATE ${PROJECT_SOURCE_DIR}/tests/common ${CMAKE_CURRENT_SOURCE_DIR}/net)
target_compile_definitions(bench_view_load PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_view_load PRIVATE ${PERCEPT_WARNINGS})

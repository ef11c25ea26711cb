# Third-party libraries, all from Debian 12 packages (scripts/setup.sh installs them).
# Heavy headers (OpenCV, PCL, dlib) are only ever included from .cpp files.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn objdetect ml calib3d aruco)
# Ceres: the calibration's joint pose-graph solve (percept::calib).
find_package(Ceres 2.1 REQUIRED)
find_package(ZLIB REQUIRED)
# Cyclone DDS: the camera network's middleware (percept::net; idlc compiles its IDL).
find_package(CycloneDDS REQUIRED)
find_package(dlib REQUIRED)
# PCL: the reference people detector (percept_detect_pcl) and comparison tests/benchmarks.
find_package(PCL 1.10 REQUIRED COMPONENTS common io search kdtree octree features filters sample_consensus segmentation people)
set(PCL_PEOPLE_LIBRARIES ${PCL_LIBRARIES})
set(PCL_FALL_LIBRARIES ${PCL_LIBRARIES})
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(SQLite3 REQUIRED)

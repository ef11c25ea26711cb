percept_add_module(calib
  SOURCES Board.cpp Aruco.cpp Detection.cpp OpenCvBridge.cpp IntrinsicCalibration.cpp NetworkCalibration.cpp BoardSimulation.cpp Report.cpp PeopleRefinement.cpp Floor.cpp
  PUBLIC_DEPS percept::core percept::detect
  PRIVATE_DEPS percept::io percept::cloud opencv_core opencv_imgproc opencv_calib3d opencv_aruco Ceres::ceres ZLIB::ZLIB)

percept_add_test(test_calib
  SOURCES BoardTest.cpp IntrinsicCalibrationTest.cpp NetworkCalibrationTest.cpp
  LIBS percept::calib percept::sim percept::io opencv_core opencv_calib3d opencv_imgcodecs opencv_aruco)

percept_add_test(test_detect SOURCES DetectTest.cpp RealDetectTest.cpp
  LIBS percept::detect percept::detect_pcl percept::sim percept::io percept::nn percept::cloud)

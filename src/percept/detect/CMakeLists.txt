percept_add_module(detect
  SOURCES GroundPlane.cpp PeopleDetector.cpp PersonClassifier.cpp SvmTraining.cpp ClassifierImage.cpp FrameDetector.cpp
  PUBLIC_DEPS percept::core percept::cloud
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_objdetect yaml-cpp dlib::dlib)

# PCL's people detector as a reference for comparison tests, benchmarks and `percept detect --pcl`.
percept_add_module(detect_pcl
  SOURCES PclPeople.cpp
  PUBLIC_DEPS percept::detect
  PRIVATE_DEPS ${PCL_PEOPLE_LIBRARIES} yaml-cpp)
target_include_directories(percept_detect_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(percept_detect_pcl PRIVATE ${PCL_DEFINITIONS})

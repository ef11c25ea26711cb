percept_add_test(test_fusion
  SOURCES ForestTest.cpp GeometryTest.cpp SkeletonTest.cpp
  LIBS percept::eval percept::train percept::fusion percept::detect percept::cloud percept::sim percept::io percept::nn)

percept_add_test(test_fall
  SOURCES FallModelTest.cpp FallDetectorTest.cpp ValidatorTest.cpp
  LIBS percept::eval percept::pipeline percept::fall percept::io percept::sim percept::cloud)

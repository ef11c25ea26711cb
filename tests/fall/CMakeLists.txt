percept_add_test(test_fall
  SOURCES FallModelTest.cpp FallDetectorTest.cpp FallExperimentTest.cpp ValidatorTest.cpp
  LIBS percept::eval percept::train percept::pipeline percept::fall percept::io percept::sim percept::cloud)

# Four 300 s patrols of home-patrol: ctest -L long.
add_executable(test_fall_long PatrolLongTest.cpp)
target_link_libraries(test_fall_long PRIVATE percept_test_support GTest::gtest_main percept::eval percept::nn)
target_compile_options(test_fall_long PRIVATE ${PERCEPT_WARNINGS})
gtest_discover_tests(test_fall_long DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 1800)

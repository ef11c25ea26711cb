percept_add_test(test_sim
  SOURCES
    BodyMotionTest.cpp
    RenderSensorTest.cpp
    SimulatorTest.cpp
  LIBS percept::sim)

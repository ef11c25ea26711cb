percept_add_test(test_pose
  SOURCES PoseNetTest.cpp PoseNetTfjsTest.cpp MoveNetTest.cpp OpenPoseTest.cpp LiftingTest.cpp TriangulationTest.cpp OracleTest.cpp
  LIBS percept::pose percept::io nlohmann_json::nlohmann_json)

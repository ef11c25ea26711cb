percept_add_test(test_pose
  SOURCES PoseNetTest.cpp
  LIBS percept::pose percept::io)

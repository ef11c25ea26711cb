percept_add_test(test_core
  SOURCES
    DepthTest.cpp
    ErrorLogTest.cpp
    ImageTest.cpp
    IntrinsicsTest.cpp
    PointCloudTest.cpp
    SkeletonTest.cpp
    TransformTest.cpp
    StatisticsTest.cpp
    UnionFindTest.cpp
    RansacTest.cpp
    MapTrajectoryTest.cpp
  LIBS percept::core opencv_core opencv_calib3d)

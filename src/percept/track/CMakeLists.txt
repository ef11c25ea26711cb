percept_add_module(track
  SOURCES MotionModel.cpp KalmanFilter.cpp UnscentedKalmanFilter.cpp AlphaBetaFilter.cpp MovingAverageFilter.cpp
          Hungarian.cpp ReorderBuffer.cpp SkeletonTracker.cpp PeopleTracker.cpp
  PUBLIC_DEPS percept::core)

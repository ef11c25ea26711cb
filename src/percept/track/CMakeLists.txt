percept_add_module(track
  SOURCES Filters.cpp Hungarian.cpp SkeletonTracker.cpp PeopleTracker.cpp
  PUBLIC_DEPS percept::core)

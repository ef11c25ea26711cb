percept_add_test(test_track SOURCES TrackTest.cpp SkeletonTrackerTest.cpp PeopleTrackerTest.cpp LIBS percept::track percept::sim)

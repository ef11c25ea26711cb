percept_add_test(test_track SOURCES TrackTest.cpp LIBS percept::track)

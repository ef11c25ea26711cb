percept_add_test(test_train
  SOURCES PersonTrainingTest.cpp
  LIBS percept::train percept::io)

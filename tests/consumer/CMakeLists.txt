# The installed package works for a downstream project: install percept into a scratch prefix,
# then configure, build and run a tiny consumer against it with find_package(percept).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DPERCEPT_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunConsumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS "unit;install" TIMEOUT 600)

find_package(GTest REQUIRED)
include(GoogleTest)

add_library(percept_test_support STATIC common/TestSupport.cpp)
target_include_directories(percept_test_support PUBLIC common)
target_link_libraries(percept_test_support PUBLIC GTest::gtest percept::core)
target_compile_definitions(percept_test_support PUBLIC PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# percept_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable per module.
function(percept_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE percept_test_support GTest::gtest_main ${T_LIBS})
  target_compile_options(${name} PRIVATE ${PERCEPT_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(cloud)
add_subdirectory(sim)
add_subdirectory(track)
add_subdirectory(apps)
add_subdirectory(consumer)

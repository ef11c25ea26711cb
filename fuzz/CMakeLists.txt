# libFuzzer targets, one per reader (PERCEPT_FUZZ=ON, clang only; docs/reliability.md).
# Each is fuzz_<name>; `ctest -L fuzz` runs each for PERCEPT_FUZZ_SECONDS on a corpus made of
# the seeds in fuzz/corpus/<name>/ and the repository's own files of that kind. New inputs go to
# build/fuzz/corpus/<name>/, crashes to build/fuzz/crashes/; a crash found becomes a seed here.
set(PERCEPT_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")

# Seeds from the repository (beside fuzz/corpus/<name>/).
set(seeds_network_yaml ${PROJECT_SOURCE_DIR}/config/network.example.yaml)
set(seeds_pipeline_yaml ${PROJECT_SOURCE_DIR}/config/pipeline.yaml ${PROJECT_SOURCE_DIR}/config/oracle-shelf.yaml)
file(GLOB seeds_scenario_yaml ${PROJECT_SOURCE_DIR}/config/scenarios/*.yaml)
set(seeds_tfjs_model ${PROJECT_SOURCE_DIR}/tests/nn/fixtures/ops/model.json)
set(seeds_fall_model ${PROJECT_SOURCE_DIR}/models/percept/fall_cluster_svm.yaml)
set(seeds_person_classifier ${PROJECT_SOURCE_DIR}/models/percept/person_hog_ir.yaml)
set(seeds_body_part_forest ${PROJECT_SOURCE_DIR}/models/percept/body_parts_forest.bpf)

set(targets network_yaml pipeline_yaml scenario_yaml pcd ply intrinsics calibration_formats tfjs_weights tfjs_model
    fall_model person_classifier occupancy_map track_stream recording body_part_forest)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/crashes)
foreach(t IN LISTS targets)
  add_executable(fuzz_${t} FuzzReaders.cpp)
  target_compile_definitions(fuzz_${t} PRIVATE PERCEPT_FUZZ_TARGET="${t}")
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${t} PRIVATE percept::io percept::nn percept::pipeline percept::sim percept::fall
                        percept::detect percept::fusion)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${t})
  file(MAKE_DIRECTORY ${corpus})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    file(GLOB own ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}/*)
    file(COPY ${own} DESTINATION ${corpus})
  endif()
  foreach(seed IN LISTS seeds_${t})
    if(EXISTS ${seed})
      file(COPY ${seed} DESTINATION ${corpus})
    endif()
  endforeach()
  add_test(NAME fuzz.${t}
           COMMAND fuzz_${t} -max_total_time=${PERCEPT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crashes/${t}- ${corpus})
  set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()

# libFuzzer targets, one per parser, each calling the function its tool calls. Built only with
# -DTASKREC_FUZZ=ON and clang (CMAKE_CXX_COMPILER=clang++-14), in a build folder of their own: the whole
# project is then compiled with ASan, UBSan and libFuzzer's coverage. tools/fuzz.sh builds and runs them;
# seed corpora are in corpus/<target>/.
set(TASKREC_FUZZ_TARGETS
  fuzz_yaml_runtime fuzz_yaml_task_model fuzz_yaml_scenario fuzz_yaml_gestures fuzz_yaml_objects_svm
  fuzz_replay_index fuzz_replay_taskrec fuzz_replay_skeleton fuzz_replay_truth fuzz_replay_faults fuzz_fakenect_frames
  fuzz_pcd fuzz_lzf fuzz_depth_image fuzz_corpus_csv fuzz_targz fuzz_import_breakfast fuzz_import_egtea
  fuzz_import_50salads fuzz_import_epic fuzz_evidence fuzz_msrc12_csv fuzz_msrc12_tagstream)
set(fuzz_libs_fuzz_yaml_runtime taskrec_runtime_io)
set(fuzz_libs_fuzz_yaml_task_model taskrec_io)
set(fuzz_libs_fuzz_yaml_scenario taskrec_runtime_io)
set(fuzz_libs_fuzz_yaml_gestures taskrec_gestures)
set(fuzz_libs_fuzz_yaml_objects_svm taskrec_objects_model_io)
foreach(t fuzz_replay_index fuzz_replay_taskrec fuzz_replay_skeleton fuzz_replay_truth fuzz_replay_faults)
  set(fuzz_libs_${t} taskrec_hal_replay taskrec_runtime_io)
endforeach()
set(fuzz_libs_fuzz_fakenect_frames taskrec_hal_replay)
set(fuzz_libs_fuzz_pcd taskrec_perception_io)
set(fuzz_libs_fuzz_lzf taskrec_perception_io)
set(fuzz_libs_fuzz_depth_image taskrec_perception_io)
foreach(t fuzz_corpus_csv fuzz_targz fuzz_import_breakfast fuzz_import_egtea fuzz_import_50salads fuzz_import_epic
        fuzz_evidence)
  set(fuzz_libs_${t} taskrec_tooling)
endforeach()
set(fuzz_libs_fuzz_msrc12_csv taskrec_actions_tooling)
set(fuzz_libs_fuzz_msrc12_tagstream taskrec_actions_tooling)

add_custom_target(taskrec_fuzz)
foreach(t ${TASKREC_FUZZ_TARGETS})
  add_executable(${t} ${t}.cpp)
  target_include_directories(${t} PRIVATE ${TASKREC_ROOT})
  target_compile_definitions(${t} PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
  target_link_libraries(${t} PRIVATE ${fuzz_libs_${t}})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(taskrec_fuzz ${t})
endforeach()

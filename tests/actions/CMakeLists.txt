# Actions tests: invariant features, the HMMs against brute force, training, the recogniser, the
# MSRC-12 reader and the train/test tool on the real data (skipped when the data are absent).
add_executable(taskrec_actions_tests test_features.cpp test_hmm.cpp test_recognizer.cpp test_spotter.cpp)
target_link_libraries(taskrec_actions_tests PRIVATE taskrec_test_main taskrec_actions)
target_include_directories(taskrec_actions_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_actions_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_actions_tests)

# The MSRC-12 reader and the train/test tool (they read files through the tools' OpenCV-linked helpers).
if(TASKREC_WITH_OPENCV)
add_executable(taskrec_actions_tool_tests test_msrc12.cpp test_msrc12_loso.cpp test_sim_gestures.cpp)
target_link_libraries(taskrec_actions_tool_tests PRIVATE taskrec_test_main taskrec_actions_tooling taskrec_tool_common)
target_include_directories(taskrec_actions_tool_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_actions_tool_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_actions_tool_tests)

# The tool as a process: a folder without MSRC-12 files and an unknown protocol exit 2.
add_test(NAME "taskrec-train-gestures: a folder without MSRC-12 files exits 2"
  COMMAND sh -c "\"$1\" --msrc12 /nonexistent --protocol cross-performer; test $? -eq 2" sh
  $<TARGET_FILE:taskrec-train-gestures>)
add_test(NAME "taskrec-train-gestures: --sim with no held-out user exits 2"
  COMMAND sh -c "\"$1\" --sim --users 4 --train-users 4; test $? -eq 2" sh $<TARGET_FILE:taskrec-train-gestures>)
add_test(NAME "taskrec-train-gestures: --sim --spotting --out writes a gesture file"
  COMMAND sh -c "f=\"\${TMPDIR:-/tmp}/taskrec_$$_gestures.yaml\"; \"$1\" --sim --users 4 --train-users 3 --repetitions 5 --spotting --json --out \"$f\" | grep -q '\"spotting\":' && grep -q '^gestures:' \"$f\"; r=$?; rm -f \"$f\"; exit $r" sh
  $<TARGET_FILE:taskrec-train-gestures>)
add_test(NAME "taskrec-train-gestures: --evaluate on a missing folder exits 2"
  COMMAND sh -c "\"$1\" --msrc12 /nonexistent --evaluate /nonexistent.yaml --json; test $? -eq 2" sh
  $<TARGET_FILE:taskrec-train-gestures>)
add_test(NAME "taskrec-train-gestures: --evaluate with --save exits 2"
  COMMAND sh -c "\"$1\" --msrc12 . --evaluate a.yaml --save b.yaml; test $? -eq 2" sh $<TARGET_FILE:taskrec-train-gestures>)
add_test(NAME "taskrec-train-gestures: --normalise-subject with --save exits 2"
  COMMAND sh -c "\"$1\" --msrc12 . --normalise-subject --save b.yaml; test $? -eq 2" sh $<TARGET_FILE:taskrec-train-gestures>)
add_test(NAME "taskrec-train-gestures: an unknown protocol exits 2"
  COMMAND sh -c "\"$1\" --msrc12 . --protocol both; test $? -eq 2" sh $<TARGET_FILE:taskrec-train-gestures>)
endif()

# Its own executable: it replaces the global operator new to count allocations.
add_executable(taskrec_actions_alloc_tests test_actions_alloc.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_actions_alloc_tests PRIVATE taskrec_test_main taskrec_actions)
target_include_directories(taskrec_actions_alloc_tests PRIVATE ${TASKREC_ROOT})
doctest_discover_tests(taskrec_actions_alloc_tests)

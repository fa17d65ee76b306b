# Actions tests (issue 5): invariant features, the HMMs against brute force, training, the recogniser, the
# MSRC-12 reader and the train/test tool on the real data (skipped when the data are absent).
add_executable(taskrec_actions_tests test_features.cpp test_hmm.cpp test_recognizer.cpp)
target_link_libraries(taskrec_actions_tests PRIVATE taskrec_test_main taskrec_actions)
target_include_directories(taskrec_actions_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_actions_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_actions_tests)

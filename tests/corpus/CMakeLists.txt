# Tests of the corpus tools: the CSV corpus, the importers, training from a corpus, the metrics
# and the baselines, `taskrec-dbn import/train/eval`. Tests that need ../shared/data skip when it is absent.
add_executable(taskrec_corpus_tests
  test_corpus.cpp
  test_importers.cpp
  test_metrics.cpp
  test_eval_cli.cpp
)
target_link_libraries(taskrec_corpus_tests PRIVATE taskrec_test_main taskrec_tooling)
target_compile_definitions(taskrec_corpus_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_corpus_tests)

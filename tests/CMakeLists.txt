# Tests: doctest, every test case registered with CTest. Tests that need ../shared/data skip with a message
# when it is absent.
include(doctest)

set(TASKREC_SHARED_DATA "${TASKREC_ROOT}/../shared/data" CACHE PATH "The shared real-data folder")

add_library(taskrec_test_main STATIC test_main.cpp)
target_link_libraries(taskrec_test_main PUBLIC doctest::doctest)

# Random task models of any size (tests/support): a fixture of the brute-force tests and of taskrec-bench.
add_library(taskrec_synthetic_model STATIC support/synthetic_model.cpp)
target_include_directories(taskrec_synthetic_model PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_synthetic_model PUBLIC taskrec_algo)

# The task DBN: model files, learning, filtering against brute force, prediction, correction.
add_executable(taskrec_dbn_tests
  test_yaml.cpp
  test_model_config.cpp
  test_learn.cpp
  test_filter.cpp
  test_contexts.cpp
  test_prediction.cpp
  test_correction.cpp
)
target_link_libraries(taskrec_dbn_tests PRIVATE taskrec_test_main taskrec_tool_common taskrec_synthetic_model)
target_compile_definitions(taskrec_dbn_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_dbn_tests)

# Its own executable: it replaces the global operator new to count allocations.
add_executable(taskrec_alloc_tests test_allocations.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_alloc_tests PRIVATE taskrec_test_main taskrec_tool_common taskrec_synthetic_model)
target_compile_definitions(taskrec_alloc_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
doctest_discover_tests(taskrec_alloc_tests)

# The DBN tool, the paper's experiments and the plots (OpenCV).
if(TASKREC_WITH_OPENCV)
  add_executable(taskrec_tests test_backoff.cpp test_paper.cpp test_dbn_cli.cpp test_json.cpp test_plot.cpp)
  target_link_libraries(taskrec_tests PRIVATE taskrec_test_main taskrec_tooling ${OpenCV_LIBS})
  target_compile_definitions(taskrec_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
    TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
  doctest_discover_tests(taskrec_tests)
  add_subdirectory(corpus)
endif()

# The HAL and loop tests, each folder with its own executables.
add_subdirectory(hal)
add_subdirectory(loop)
add_subdirectory(actions)
add_subdirectory(objects)
if(TASKREC_WITH_OPENCV)
  add_subdirectory(body)
  add_subdirectory(reliability)
endif()
add_subdirectory(scene)

# The layer check of .ci/run: it passes on the repository and fails on a planted upward include.
add_test(NAME "ci: the layer check fails on a planted upward include and on a file over 500 lines"
  COMMAND bash ${TASKREC_ROOT}/tests/ci_layers_test.sh ${TASKREC_ROOT})

# Reliability: every crash of the tools' and parsers' table as a regression test with its
# input, generated in the test, and every input once accepted silently, now refused with one line.
find_package(ZLIB REQUIRED)
add_executable(taskrec_reliability_tests test_crash_table.cpp test_refused_inputs.cpp test_text_safety.cpp
  test_numerics.cpp)
target_link_libraries(taskrec_reliability_tests PRIVATE taskrec_test_main taskrec_tooling taskrec_perception_io
  taskrec_objects_model_io taskrec_runtime_io taskrec_hal_replay ZLIB::ZLIB)
target_include_directories(taskrec_reliability_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_reliability_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
# The tests run the tools themselves: build them first.
add_dependencies(taskrec_reliability_tests taskrec taskrec-perceive taskrec-depth-skeleton taskrec-sim-snapshot
  taskrec-bench taskrec-dbn taskrec-train-gestures taskrec-plot)
doctest_discover_tests(taskrec_reliability_tests)

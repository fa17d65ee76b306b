# HAL tests: the contract suite against each backend, the replay format on the real NYU frame, the
# simulated kitchen. The libfreenect backend runs the same contract through Debian's fakenect in its own
# executable, with fakenect's libfreenect.so put first on LD_LIBRARY_PATH.
add_executable(taskrec_hal_tests test_contract.cpp test_replay.cpp test_sim.cpp)
target_link_libraries(taskrec_hal_tests PRIVATE taskrec_test_main taskrec_runtime_io taskrec_hal_fake
  taskrec_hal_replay)
target_include_directories(taskrec_hal_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_hal_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_hal_tests)

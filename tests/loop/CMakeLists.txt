# Loop tests: golden recordings, fault injection, stage timing, the binary's body. The allocation test is
# its own executable because it replaces the global operator new.
add_executable(taskrec_loop_tests test_loop.cpp test_app.cpp test_view.cpp test_two_kinects.cpp
  test_scenarios.cpp test_golden.cpp test_event_schema.cpp test_scheduler.cpp)
target_link_libraries(taskrec_loop_tests PRIVATE taskrec_test_main taskrec_app taskrec_tooling)
target_include_directories(taskrec_loop_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_loop_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_loop_tests)

add_executable(taskrec_loop_alloc_tests test_loop_alloc.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_loop_alloc_tests PRIVATE taskrec_test_main taskrec_app taskrec_tooling)
target_include_directories(taskrec_loop_alloc_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_loop_alloc_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_loop_alloc_tests)

# The binary as a process: help, a short fast simulated run, and the exit code of a missing recording.
add_test(NAME "taskrec binary: --help exits 0" COMMAND taskrec --help)
add_test(NAME "taskrec binary: 60 fast simulated cycles exit 0" COMMAND taskrec --fast --frames 60 --quiet)
add_test(NAME "taskrec binary: a missing recording exits 2"
  COMMAND sh -c "\"$1\" --replay /nonexistent/recording --fast; test $? -eq 2" sh $<TARGET_FILE:taskrec>)

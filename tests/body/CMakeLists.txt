# The depth-only skeleton: bad input, the simulator's ground truth, the real Skeltrack frames
# (skipped when ../shared/data is absent), the loop's depth_skeleton stage, and in their own executable (it
# replaces the global operator new) the per-frame allocation count and the stage in firmware_like's loop.
add_executable(taskrec_body_tests test_depth_skeleton.cpp test_sim_skeleton.cpp test_skeltrack.cpp
  test_depth_skeleton_stage.cpp)
target_link_libraries(taskrec_body_tests PRIVATE taskrec_test_main taskrec_body_tooling taskrec_loop
  ${OpenCV_LIBS})
target_include_directories(taskrec_body_tests PRIVATE ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(taskrec_body_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_body_tests)

add_executable(taskrec_body_alloc_tests test_body_alloc.cpp test_body_loop.cpp
  ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_body_alloc_tests PRIVATE taskrec_test_main taskrec_body_tooling taskrec_loop)
target_include_directories(taskrec_body_alloc_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_body_alloc_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}"
  TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_body_alloc_tests)

add_test(NAME "taskrec-depth-skeleton: a missing file exits 2"
  COMMAND sh -c "\"$1\" /nonexistent/depth.png; test $? -eq 2" sh $<TARGET_FILE:taskrec-depth-skeleton>)
add_test(NAME "taskrec-bench skeleton: runs, tracks and allocates nothing per frame"
  COMMAND sh -c "TASKREC_SHARED_DATA=\"$3\" \"$1\" skeleton --seconds 0.01 --json > \"$2\" && grep -q '\"case\":\"sim prepare_tea_1\"' \"$2\" && ! grep -v '\"allocations_per_frame\":0}' \"$2\""
  sh $<TARGET_FILE:taskrec-bench> ${CMAKE_CURRENT_BINARY_DIR}/bench_skeleton.json ${TASKREC_SHARED_DATA})

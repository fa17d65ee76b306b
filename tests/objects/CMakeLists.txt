# Objects tests: synthetic scenes, the PCD and depth-image readers, real frames from
# ../shared/data (skipped when absent). The allocation test is its own executable because it replaces the
# global operator new.
# The segmentation on synthetic scenes and the descriptor: algo/objects alone.
add_executable(taskrec_objects_core_tests test_segmenter.cpp test_descriptor.cpp test_surface.cpp test_gather.cpp)
target_link_libraries(taskrec_objects_core_tests PRIVATE taskrec_test_main taskrec_objects)
target_include_directories(taskrec_objects_core_tests PRIVATE ${TASKREC_ROOT})
doctest_discover_tests(taskrec_objects_core_tests)

# The rest reads real frames and trains the SVM with OpenCV.
if(NOT TASKREC_WITH_OPENCV)
  return()
endif()
add_executable(taskrec_objects_tests test_pcd.cpp test_real_data.cpp)
target_link_libraries(taskrec_objects_tests PRIVATE taskrec_test_main taskrec_perception_io)
target_include_directories(taskrec_objects_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_objects_tests PRIVATE TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}")
doctest_discover_tests(taskrec_objects_tests)

# Teaching the recogniser from labelled recordings (simulated ones, written in the test).
add_executable(taskrec_teach_objects_tests test_teach_objects.cpp)
target_link_libraries(taskrec_teach_objects_tests PRIVATE taskrec_test_main taskrec_objects_training taskrec_runtime_io)
target_include_directories(taskrec_teach_objects_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_teach_objects_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
doctest_discover_tests(taskrec_teach_objects_tests)

add_executable(taskrec_objects_alloc_tests test_objects_alloc.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec_objects_alloc_tests PRIVATE taskrec_test_main taskrec_perception_io taskrec_objects_model_io)
target_include_directories(taskrec_objects_alloc_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_objects_alloc_tests PRIVATE TASKREC_SHARED_DATA="${TASKREC_SHARED_DATA}"
  TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
doctest_discover_tests(taskrec_objects_alloc_tests)

# taskrec-perceive as a process: bad input exits 2 with a message, a good frame prints its JSON.
add_test(NAME "taskrec-perceive: a missing file exits 2"
  COMMAND sh -c "\"$1\" /nonexistent/frame.pcd; test $? -eq 2" sh $<TARGET_FILE:taskrec-perceive>)
add_test(NAME "taskrec-perceive: a depth image without --intrinsics exits 2"
  COMMAND sh -c "\"$1\" /nonexistent/depth.png 2>&1 | grep -q 'needs --intrinsics' && { \"$1\" /nonexistent/depth.png; test $? -eq 2; }"
  sh $<TARGET_FILE:taskrec-perceive>)
add_test(NAME "taskrec-perceive: a tolerance of 5 voxels exits 2"
  COMMAND sh -c "\"$1\" x.pcd --tolerance 0.05; test $? -eq 2" sh $<TARGET_FILE:taskrec-perceive>)
set(TASKREC_MILK_PCD "${TASKREC_SHARED_DATA}/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd")
add_test(NAME "taskrec-perceive: the milk-carton frame gives a plane, clusters and 0 allocations (skips without data)"
  COMMAND sh -c "test ! -e \"$2\" && { echo skipped: $2 absent; exit 0; }; \"$1\" \"$2\" --repeat 3 > \"$3\" && grep -q '\"allocations\":0' \"$3\" && grep -q '\"plane\":\\[' \"$3\" && grep -q '\"centroid\"' \"$3\""
  sh $<TARGET_FILE:taskrec-perceive> ${TASKREC_MILK_PCD} ${CMAKE_CURRENT_BINARY_DIR}/perceive_milk.json)
# None of the real frame's objects was taught: with the committed model every cluster must be unknown.
add_test(NAME "taskrec-perceive: every cluster of the real milk-carton frame is unknown to the committed model (skips without data)"
  COMMAND sh -c "test ! -e \"$2\" && { echo skipped: $2 absent; exit 0; }; \"$1\" \"$2\" > \"$3\" && grep -q '\"label\":\"unknown\"' \"$3\" && ! grep -o '\"label\":[^,]*' \"$3\" | grep -v -q '\"unknown\"'"
  sh $<TARGET_FILE:taskrec-perceive> ${TASKREC_MILK_PCD} ${CMAKE_CURRENT_BINARY_DIR}/perceive_milk_unknown.json)
# The real frame as a one-frame recording, two of its objects labelled by hand (pixels on the milk carton
# and the bleach bottle), taught: the path from a real frame to a taught model (docs/objects.md).
add_test(NAME "taskrec-perceive --record: the real milk-carton frame labelled and taught through a recording (skips without data)"
  COMMAND sh -c "test ! -e \"$2\" && { echo skipped: $2 absent; exit 0; }; rm -rf \"$4\" && \"$1\" \"$2\" --record \"$4\" > /dev/null && printf '0 279 150 milk_carton\\n0 285 185 milk_carton\\n0 445 185 bleach\\n0 450 215 bleach\\n' > \"$4/objects.txt\" && \"$3\" --recordings \"$4\" --out \"$4/model.yaml\" && \"$1\" \"$2\" --model \"$4/model.yaml\" | grep -q '\"label\":\"milk_carton\"'"
  sh $<TARGET_FILE:taskrec-perceive> ${TASKREC_MILK_PCD} $<TARGET_FILE:taskrec-train-objects> ${CMAKE_CURRENT_BINARY_DIR}/milk_recording)
add_test(NAME "taskrec-bench objects: runs and prints figures"
  COMMAND sh -c "TASKREC_SHARED_DATA=\"$4\" \"$1\" objects --seconds 0.01 --json > \"$2\" && { test ! -e \"$3\" || grep -q '\"allocations_per_frame\":0' \"$2\"; }"
  sh $<TARGET_FILE:taskrec-bench> ${CMAKE_CURRENT_BINARY_DIR}/bench_objects.json ${TASKREC_MILK_PCD} ${TASKREC_SHARED_DATA})

# The recogniser and the tracker: descriptor, SVM against OpenCV, the model file,
# tracking on a simulated scenario, and a small training run of taskrec-train-objects end to end.
add_executable(taskrec_objects_model_tests test_svm.cpp test_tracker.cpp)
target_link_libraries(taskrec_objects_model_tests PRIVATE taskrec_test_main taskrec_objects_training taskrec_runtime_io)
target_include_directories(taskrec_objects_model_tests PRIVATE ${TASKREC_ROOT})
target_compile_definitions(taskrec_objects_model_tests PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
doctest_discover_tests(taskrec_objects_model_tests)
add_test(NAME "taskrec-train-objects: a small training run prints its figures and writes a model file"
  COMMAND sh -c "\"$1\" --views 8 --test 3 --layouts 1 --out \"$2\" > \"$3\" && grep -q 'held-out accuracy' \"$3\" && grep -q '^support_vectors:' \"$2\""
  sh $<TARGET_FILE:taskrec-train-objects> ${CMAKE_CURRENT_BINARY_DIR}/small_objects_svm.yaml
  ${CMAKE_CURRENT_BINARY_DIR}/small_train.txt)
add_test(NAME "taskrec-perceive: with the default model every cluster gets a label and p (skips without data)"
  COMMAND sh -c "test ! -e \"$2\" && { echo skipped: $2 absent; exit 0; }; \"$1\" \"$2\" --min-points 300 > \"$3\" && grep -q '\"label\":\"' \"$3\" && grep -q '\"classify\":[0-9]' \"$3\" && ! grep -q '\"label\":null' \"$3\" && \"$1\" \"$2\" --model none | grep -q '\"label\":null'"
  sh $<TARGET_FILE:taskrec-perceive> ${TASKREC_MILK_PCD} ${CMAKE_CURRENT_BINARY_DIR}/perceive_milk_model.json)

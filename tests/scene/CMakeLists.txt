# Algorithm 1 as algorithms (algo/scene, algo/hand) and the fixed-capacity containers: hand-made scenes
# and hand paths, no loop, no HAL, no file.
add_executable(taskrec_scene_tests test_containers.cpp test_scene.cpp test_hand.cpp)
target_link_libraries(taskrec_scene_tests PRIVATE taskrec_test_main taskrec_scene)
target_include_directories(taskrec_scene_tests PRIVATE ${TASKREC_ROOT})
doctest_discover_tests(taskrec_scene_tests)

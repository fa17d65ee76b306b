# algo/: the mathematics. No HAL, no files, no clocks, no exceptions; allocation only in constructors and
# loaders, never in a per-slice or per-frame call.
add_library(taskrec_algo STATIC
  dbn/task_model.cpp
  dbn/learn.cpp
  dbn/learn_contexts.cpp
  dbn/contexts.cpp
  dbn/context_filter.cpp
  dbn/transition.cpp
  dbn/transition_max.cpp
  dbn/filter.cpp
  dbn/joint_table.cpp
  dbn/predictor.cpp
  dbn/correction.cpp
  dbn/recognizer.cpp
)
target_include_directories(taskrec_algo PUBLIC $<BUILD_INTERFACE:${TASKREC_ROOT}>)
target_link_libraries(taskrec_algo PUBLIC Eigen3::Eigen)
target_compile_options(taskrec_algo PRIVATE -fno-exceptions)

# algo/actions/: invariant motion features, gesture HMMs, the sliding-window recogniser and (load-time)
# Baum-Welch training.
add_library(taskrec_actions STATIC
  actions/features.cpp
  actions/hmm.cpp
  actions/recognizer.cpp
  actions/train.cpp
  actions/spotter.cpp
  actions/gesture_pipeline.cpp
)
target_include_directories(taskrec_actions PUBLIC $<BUILD_INTERFACE:${TASKREC_ROOT}>)
target_compile_options(taskrec_actions PRIVATE -fno-exceptions)

# The objects module: depth to points, voxel grid, table plane, clusters. Same rules as above.
add_library(taskrec_objects STATIC
  objects/depth_to_points.cpp
  objects/segmenter.cpp
  objects/segmenter_organized.cpp
  objects/plane_fit.cpp
  objects/descriptor.cpp
  objects/surface.cpp
  objects/svm.cpp
  objects/recognizer.cpp
  objects/tracker.cpp
)
target_include_directories(taskrec_objects PUBLIC $<BUILD_INTERFACE:${TASKREC_ROOT}>)
target_link_libraries(taskrec_objects PUBLIC Eigen3::Eigen)
target_compile_options(taskrec_objects PRIVATE -fno-exceptions)

# The depth-only skeleton: the person, the torso and the hands as geodesic extrema of a subsampled
# depth graph, for the libfreenect backend. Same rules as above.
add_library(taskrec_body STATIC
  body/depth_skeleton.cpp
  body/depth_skeleton_track.cpp
)
target_include_directories(taskrec_body PUBLIC ${TASKREC_ROOT})
target_compile_options(taskrec_body PRIVATE -fno-exceptions)

# Algorithm 1 of the paper as algorithms: the table scene across segmentations (algo/scene) and the hand
# (algo/hand: its history, rest, grasp and the object it holds). Same rules as above.
add_library(taskrec_scene STATIC
  scene/scene.cpp
  hand/hand.cpp
)
target_include_directories(taskrec_scene PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_scene PUBLIC taskrec_objects)
target_compile_options(taskrec_scene PRIVATE -fno-exceptions)

# tools/: host-side programs. They may allocate and throw; they call algo/ and firmware_like/ for the work.
# The parts that draw or read images need OpenCV and are built only with TASKREC_WITH_OPENCV (the default).

# The readers of JSON and of the soft-evidence lines.
add_library(taskrec_tool_common STATIC
  common/json_reader.cpp
  common/evidence_input.cpp
)
target_include_directories(taskrec_tool_common PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_tool_common PUBLIC taskrec_io taskrec_events taskrec_algo)

# taskrec-score: a run's observations scored from its events against a scenario's or recording's truth.
add_library(taskrec_score_events STATIC score/score_events.cpp)
target_include_directories(taskrec_score_events PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_score_events PUBLIC taskrec_score taskrec_tool_common)
add_executable(taskrec-score score/score_main.cpp)
target_compile_definitions(taskrec-score PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
target_link_libraries(taskrec-score PRIVATE taskrec_score_events taskrec_runtime_io taskrec_hal_fake taskrec_hal_replay)

if(TASKREC_WITH_OPENCV)
# Every tool checks its command-line numbers and output paths through tools/common/cli_args.hpp.
add_library(taskrec_cli STATIC common/cli_args.cpp)
target_include_directories(taskrec_cli PUBLIC ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec_cli PUBLIC taskrec_hal_common)
# check_image_output(): asks OpenCV's image codecs, so only the tools that write images with them link it.
add_library(taskrec_image_cli STATIC common/image_output.cpp)
target_link_libraries(taskrec_image_cli PUBLIC taskrec_cli ${OpenCV_LIBS})

# The plots are drawn with opencv_core and opencv_imgproc and written with libpng (common/png_write.cpp),
# so that taskrec-dbn and taskrec-plot do not load OpenCV's image codecs (on Debian they bring GDAL:
# about 40 MB more resident, docs/benchmarks.md). libpng is what those codecs use for PNG themselves.
find_package(PNG REQUIRED)

add_library(taskrec_tooling STATIC
  common/plot.cpp
  dbn/dbn_cli.cpp
  dbn/paper.cpp
  dbn/paper_report.cpp
  corpus/corpus.cpp
  corpus/corpus_model.cpp
  corpus/importers.cpp
  corpus/recordings_corpus.cpp
  corpus/targz.cpp
  eval/eval.cpp
  eval/eval_cli.cpp
  eval/experiments.cpp
  eval/metrics.cpp
  eval/models.cpp
  plot/events_plot.cpp
  common/png_write.cpp
)
target_include_directories(taskrec_tooling PUBLIC ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec_tooling PUBLIC taskrec_tool_common taskrec_cli taskrec_hal_replay opencv_core opencv_imgproc PNG::PNG)
# zlib reads the datasets' groundTruth.tar.gz in-process (tools/corpus/targz.cpp): no temporary directory and
# no external `tar`. It is on every Debian machine that has OpenCV (libopencv depends on zlib1g).
find_package(ZLIB REQUIRED)
target_link_libraries(taskrec_tooling PRIVATE ZLIB::ZLIB)
target_compile_definitions(taskrec_tooling PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")

add_executable(taskrec-dbn dbn/main.cpp)
target_link_libraries(taskrec-dbn PRIVATE taskrec_tooling)
endif()

# taskrec-record: a hardware session recorded through the runtime's own loop.
add_executable(taskrec-record record/record_main.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec-record PRIVATE taskrec_app)

if(TASKREC_WITH_OPENCV)
# taskrec-plot: a run's events as PNG plots.
add_executable(taskrec-plot plot/plot_main.cpp)
target_link_libraries(taskrec-plot PRIVATE taskrec_tooling)

add_executable(taskrec-bench bench/bench_main.cpp bench/bench_dbn.cpp bench/bench_loop.cpp bench/bench_hmm.cpp
  bench/bench_objects.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_compile_definitions(taskrec-bench PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
target_link_libraries(taskrec-bench PRIVATE taskrec_tooling taskrec_synthetic_model taskrec_loop taskrec_hal_fake taskrec_hal_replay
  taskrec_actions taskrec_perception_io taskrec_objects_model_io)

# taskrec-sim-snapshot: pictures of the simulated kitchen (docs/hal.md).
add_executable(taskrec-sim-snapshot sim/snapshot_main.cpp)
target_include_directories(taskrec-sim-snapshot PRIVATE ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec-sim-snapshot PRIVATE taskrec_runtime_io taskrec_hal_fake taskrec_image_cli ${OpenCV_LIBS})
target_compile_definitions(taskrec-sim-snapshot PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
endif()

if(TASKREC_WITH_OPENCV)
# Gesture recognition: the MSRC-12 reader, the train/test protocols and taskrec-train-gestures.
add_library(taskrec_actions_tooling STATIC actions/msrc12.cpp actions/gesture_eval.cpp actions/msrc12_cli.cpp actions/sim_users.cpp
  actions/sim_gesture_eval.cpp actions/scenario_spotting.cpp)
target_include_directories(taskrec_actions_tooling PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_actions_tooling PUBLIC taskrec_actions taskrec_gestures taskrec_hal_fake taskrec_runtime_io taskrec_cli)

add_executable(taskrec-train-gestures actions/train_gestures_main.cpp)
target_link_libraries(taskrec-train-gestures PRIVATE taskrec_actions_tooling taskrec_events)
endif()

if(TASKREC_WITH_OPENCV)
# Objects: readers of real frames (PCD, depth images) and taskrec-perceive.
add_library(taskrec_perception_io STATIC perception/lzf.cpp perception/pcd_reader.cpp perception/depth_image.cpp)
target_include_directories(taskrec_perception_io PUBLIC ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec_perception_io PUBLIC taskrec_objects taskrec_cli ${OpenCV_LIBS})
# The recogniser's model file (start-up code, yaml_lite), the simulated training views and the SVM training.
add_library(taskrec_objects_training STATIC perception/sim_views.cpp perception/svm_train.cpp
  perception/recording_views.cpp perception/train_from_recordings.cpp)
target_include_directories(taskrec_objects_training PUBLIC ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec_objects_training PUBLIC taskrec_objects_model_io taskrec_hal_fake taskrec_hal_replay
  taskrec_runtime_config ${OpenCV_LIBS})
add_executable(taskrec-train-objects perception/train_objects_main.cpp)
target_link_libraries(taskrec-train-objects PRIVATE taskrec_objects_training taskrec_cli)
target_compile_definitions(taskrec-train-objects PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
add_executable(taskrec-perceive perception/perceive_main.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_link_libraries(taskrec-perceive PRIVATE taskrec_perception_io taskrec_objects_model_io taskrec_events
  taskrec_hal_replay)
target_compile_definitions(taskrec-perceive PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
endif()
# PCL's pipeline on the same frame, for the comparison in docs/objects.md; only when PCL is installed
# (Debian's libpcl-dev), never needed by the default build. Found through pkg-config, not find_package(PCL):
# Debian's PCLConfig.cmake loads VTK's, which fails the whole configuration when MPI is not installed.
pkg_check_modules(PCL QUIET IMPORTED_TARGET pcl_common pcl_io pcl_filters pcl_segmentation pcl_search pcl_kdtree
  pcl_sample_consensus)
if(PCL_FOUND)
  add_executable(taskrec-pcl-reference perception/pcl_reference_main.cpp)
  target_link_libraries(taskrec-pcl-reference PRIVATE PkgConfig::PCL)
endif()

# The depth-only skeleton: the check against the simulator's ground truth and
# taskrec-depth-skeleton (real depth images, pictures for docs/depth_skeleton.md).
if(TASKREC_WITH_OPENCV)
add_library(taskrec_body_tooling STATIC body/sim_check.cpp)
target_include_directories(taskrec_body_tooling PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_body_tooling PUBLIC taskrec_body taskrec_runtime_io taskrec_hal_fake taskrec_cli taskrec_perception_io)
add_executable(taskrec-depth-skeleton body/depth_skeleton_main.cpp)
target_include_directories(taskrec-depth-skeleton PRIVATE ${TASKREC_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec-depth-skeleton PRIVATE taskrec_body_tooling taskrec_image_cli ${OpenCV_LIBS})
target_compile_definitions(taskrec-depth-skeleton PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
# taskrec-bench skeleton (tools/bench/bench_skeleton.cpp) measures the depth skeleton.
target_sources(taskrec-bench PRIVATE bench/bench_skeleton.cpp)
target_link_libraries(taskrec-bench PRIVATE taskrec_body_tooling)
endif()

# taskrec-listen: the receiving end of `taskrec --events udp://...|unix:...` (docs/deploy.md).
add_library(taskrec_listen STATIC listen/listener.cpp)
target_include_directories(taskrec_listen PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_listen PUBLIC taskrec_hal_common)
add_executable(taskrec-listen listen/listen_main.cpp)
target_link_libraries(taskrec-listen PRIVATE taskrec_listen)

# taskrec-soak: the hour-long faulted soak of the loop (tools/soak.sh, docs/reliability.md).
add_executable(taskrec-soak soak/soak_main.cpp ${TASKREC_ROOT}/firmware_like/alloc_counter.cpp)
target_compile_definitions(taskrec-soak PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
target_link_libraries(taskrec-soak PRIVATE taskrec_cli taskrec_loop taskrec_hal_fake taskrec_hal_replay
  taskrec_runtime_io)

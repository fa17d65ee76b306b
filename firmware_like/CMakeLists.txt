# firmware_like/: the runtime. io/ holds the start-up readers (configuration, models), used by init()
# and by the tools; they allocate and return errors as values, and never run inside the loop.
add_library(taskrec_io STATIC
  io/yaml_lite.cpp
  io/yaml_fields.cpp
  io/model_config.cpp
)
target_include_directories(taskrec_io PUBLIC $<BUILD_INTERFACE:${TASKREC_ROOT}>)
target_link_libraries(taskrec_io PUBLIC taskrec_algo taskrec_hal_common)
target_compile_options(taskrec_io PRIVATE -fno-exceptions)

# Gesture recognition at run time: config/gestures.yaml's reader and writer (start-up code) and
# the per-frame gesture stage (no allocation after init()).
add_library(taskrec_gestures STATIC
  io/gesture_config.cpp
  actions/gesture_stage.cpp
)
target_link_libraries(taskrec_gestures PUBLIC taskrec_io taskrec_actions taskrec_hal_common)
target_compile_options(taskrec_gestures PRIVATE -fno-exceptions)

# The events as a schema: one struct and one writer per event type.
add_library(taskrec_events STATIC
  events/step_event.cpp
  events/loop_events.cpp
)
target_include_directories(taskrec_events PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_events PUBLIC taskrec_algo)
target_compile_options(taskrec_events PRIVATE -fno-exceptions)

# config/objects_svm.yaml's reader and writer (start-up code): read by the loop's init(), written by
# taskrec-train-objects.
add_library(taskrec_objects_model_io STATIC io/objects_model_io.cpp)
target_link_libraries(taskrec_objects_model_io PUBLIC taskrec_io taskrec_objects)
target_compile_options(taskrec_objects_model_io PRIVATE -fno-exceptions)

# The runtime configuration's reader (start-up code): the loop's. The camera poses it holds are
# hal/common's; it links no HAL backend.
add_library(taskrec_runtime_config STATIC io/runtime_config.cpp)
target_link_libraries(taskrec_runtime_config PUBLIC taskrec_io taskrec_hal_common)
target_compile_options(taskrec_runtime_config PRIVATE -fno-exceptions)

# The simulator's side of the configuration (start-up code): the scenarios' reader and the simulated
# kitchen's layout from the runtime configuration. Part of the app's backend selection (app/), and used by
# the tools; the loop does not link it, nor the simulator (.ci/check_layers.sh checks both).
add_library(taskrec_runtime_io STATIC app/scenario_config.cpp)
target_link_libraries(taskrec_runtime_io PUBLIC taskrec_runtime_config taskrec_hal_fake)
target_compile_options(taskrec_runtime_io PRIVATE -fno-exceptions)

# The loop: the scheduler, the cycle's data, the event log, and the stage components (stages/). No
# allocation after start(), no exceptions. It links no HAL backend: the app picks them.
add_library(taskrec_loop STATIC
  loop/scheduler.cpp
  loop/runtime.cpp
  loop/runtime_stats.cpp
  stages/sensor_stages.cpp
  stages/depth_skeleton_stage.cpp
  stages/gestures_stage.cpp
  stages/objects_stage.cpp
  stages/track_stage.cpp
  stages/task_dbn.cpp
  stages/task_stage.cpp
)
target_link_libraries(taskrec_loop PUBLIC taskrec_runtime_config taskrec_events taskrec_hal_replay taskrec_gestures
  taskrec_objects taskrec_objects_model_io taskrec_scene taskrec_body)
target_compile_options(taskrec_loop PRIVATE -fno-exceptions)

# Scoring the observations against a ground truth, outside the loop (which only forwards the truth into
# its events and recordings): taskrec after each cycle, taskrec-score from events.jsonl and a truth.
add_library(taskrec_score STATIC
  score/observation_scorer.cpp
  score/loop_scoring.cpp
)
target_link_libraries(taskrec_score PUBLIC taskrec_loop)
target_compile_options(taskrec_score PRIVATE -fno-exceptions)

# The binary and its testable body: HAL selection (the only place that links the backends), configuration,
# summary. The plots of --out are taskrec-plot's, run as a process after the last cycle, so the runtime
# binary links nothing of tools/. The live view (--view, --snapshot) draws with OpenCV between cycles,
# outside the loop; Debian's OpenCV image codecs bring GDAL and its dependencies (about 50 MB of resident
# libraries, docs/benchmarks.md), so the robot's binary, taskrec, is built without it (the live view's
# options are refused with a message) and taskrec-view is the same program with it. taskrec_app_core is the
# body without a live view, taskrec_app the body with OpenCV's (the tests' and taskrec-record's); the
# sources are compiled for each.
set(TASKREC_APP_SOURCES app/taskrec_app.cpp app/summary.cpp app/realtime.cpp app/config_search.cpp app/run_plots.cpp)
set(TASKREC_APP_LIBS taskrec_loop taskrec_score taskrec_runtime_io taskrec_hal_fake taskrec_hal_replay
  taskrec_hal_freenect taskrec_hal_systemd)
add_library(taskrec_app_core STATIC ${TASKREC_APP_SOURCES} app/live_view_disabled.cpp)
target_link_libraries(taskrec_app_core PUBLIC ${TASKREC_APP_LIBS})
target_compile_definitions(taskrec_app_core PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
target_compile_options(taskrec_app_core PRIVATE -fno-exceptions)
if(TASKREC_WITH_OPENCV)
  add_library(taskrec_app STATIC ${TASKREC_APP_SOURCES} app/live_view.cpp)
  target_link_libraries(taskrec_app PUBLIC ${TASKREC_APP_LIBS})
  target_include_directories(taskrec_app PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(taskrec_app PUBLIC opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
  target_compile_definitions(taskrec_app PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
  target_compile_options(taskrec_app PRIVATE -fno-exceptions)
  add_dependencies(taskrec_app taskrec-plot)
  add_dependencies(taskrec_app_core taskrec-plot)
else()
  add_library(taskrec_app INTERFACE)
  target_link_libraries(taskrec_app INTERFACE taskrec_app_core)
endif()

add_executable(taskrec taskrec_main.cpp alloc_counter.cpp)
target_link_libraries(taskrec PRIVATE taskrec_app_core)
if(TASKREC_WITH_OPENCV)
  add_executable(taskrec-view taskrec_main.cpp alloc_counter.cpp)
  target_link_libraries(taskrec-view PRIVATE taskrec_app)
endif()

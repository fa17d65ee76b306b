# firmware_like/: the runtime. io/ holds the start-up readers (configuration, models), used by init()
# and by the tools; they allocate and return errors as values, and never run inside the loop.
add_library(taskrec_io STATIC
  io/yaml_lite.cpp
  io/yaml_fields.cpp
  io/model_config.cpp
)
target_include_directories(taskrec_io PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_io PUBLIC taskrec_algo taskrec_hal_common)
target_compile_options(taskrec_io PRIVATE -fno-exceptions)

# Gesture recognition at run time (issue 5): config/gestures.yaml's reader and writer (start-up code) and
# the per-frame gesture stage (no allocation after init()).
add_library(taskrec_gestures STATIC
  io/gesture_config.cpp
  actions/gesture_stage.cpp
)
target_link_libraries(taskrec_gestures PUBLIC taskrec_io taskrec_actions taskrec_hal_common)
target_compile_options(taskrec_gestures PRIVATE -fno-exceptions)

add_library(taskrec_events STATIC
  events/step_event.cpp
)
target_include_directories(taskrec_events PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_events PUBLIC taskrec_algo)
target_compile_options(taskrec_events PRIVATE -fno-exceptions)

# config/objects_svm.yaml's reader and writer (start-up code): read by the loop's init(), written by
# taskrec-train-objects.
add_library(taskrec_objects_model_io STATIC io/objects_model_io.cpp)
target_link_libraries(taskrec_objects_model_io PUBLIC taskrec_io taskrec_objects)
target_compile_options(taskrec_objects_model_io PRIVATE -fno-exceptions)

# Readers of the runtime configuration and the simulator's scenarios (start-up code).
add_library(taskrec_runtime_io STATIC
  io/runtime_config.cpp
  io/scenario_config.cpp
)
target_link_libraries(taskrec_runtime_io PUBLIC taskrec_io taskrec_hal_common taskrec_hal_fake)
target_compile_options(taskrec_runtime_io PRIVATE -fno-exceptions)

# The loop: stage table, timing, faults, events. No allocation after start(), no exceptions.
add_library(taskrec_loop STATIC
  loop/runtime.cpp
  loop/runtime_perception.cpp
)
target_link_libraries(taskrec_loop PUBLIC taskrec_runtime_io taskrec_events taskrec_hal_replay taskrec_gestures
  taskrec_objects taskrec_objects_model_io)
target_compile_options(taskrec_loop PRIVATE -fno-exceptions)

# The binary and its testable body: HAL selection, configuration, summary.
# The live view (OpenCV) and the plots at the end (tools/plot) are host-side parts of the binary, outside
# the loop: the view draws between cycles, the plots after the last one.
add_library(taskrec_app STATIC
  app/taskrec_app.cpp
  app/live_view.cpp
)
target_include_directories(taskrec_app PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(taskrec_app PUBLIC taskrec_loop taskrec_hal_fake taskrec_hal_replay taskrec_hal_freenect
  taskrec_hal_depth_skeleton taskrec_app_plots ${OpenCV_LIBS})
target_compile_definitions(taskrec_app PRIVATE TASKREC_SOURCE_DIR="${TASKREC_ROOT}")
target_compile_options(taskrec_app PRIVATE -fno-exceptions)
add_library(taskrec_app_plots STATIC app/run_plots.cpp)
target_link_libraries(taskrec_app_plots PUBLIC taskrec_tooling)

add_executable(taskrec taskrec_main.cpp alloc_counter.cpp)
target_link_libraries(taskrec PRIVATE taskrec_app)

# firmware_like/: the runtime. io/ holds the start-up readers (configuration, models), used by init()
# and by the tools; they allocate and return errors as values, and never run inside the loop.
add_library(taskrec_io STATIC
  io/yaml_lite.cpp
  io/model_config.cpp
)
target_include_directories(taskrec_io PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_io PUBLIC taskrec_algo)
target_compile_options(taskrec_io PRIVATE -fno-exceptions)

add_library(taskrec_events STATIC
  events/step_event.cpp
)
target_include_directories(taskrec_events PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_events PUBLIC taskrec_algo)
target_compile_options(taskrec_events PRIVATE -fno-exceptions)

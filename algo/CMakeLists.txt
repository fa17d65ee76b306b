# algo/: the mathematics. No HAL, no files, no clocks, no exceptions; allocation only in constructors and
# loaders, never in a per-slice or per-frame call.
add_library(taskrec_algo STATIC
  dbn/task_model.cpp
  dbn/learn.cpp
  dbn/transition.cpp
  dbn/filter.cpp
  dbn/predictor.cpp
  dbn/correction.cpp
  dbn/recognizer.cpp
)
target_include_directories(taskrec_algo PUBLIC ${TASKREC_ROOT})
target_link_libraries(taskrec_algo PUBLIC Eigen3::Eigen)
target_compile_options(taskrec_algo PRIVATE -fno-exceptions)

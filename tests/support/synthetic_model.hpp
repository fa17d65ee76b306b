#pragma once
// Random task models of any size: a fixture of the brute-force tests and of the benchmarks (taskrec-bench,
// a tool, takes it from here; the tests take nothing from tools/). Sparse storage with
// `successors` listed successors per subtask and per task, a background (smoothing) mass on every other
// transition, a sticky task with a small switching mass and, optionally, listed task switches.
#include <cstdint>

#include "algo/dbn/task_model.hpp"

namespace taskrec::testing {

struct SyntheticSpec {
  std::size_t tasks = 3;
  std::size_t subtasks = 30;   // including `nothing`
  std::size_t successors = 8;  // listed successors per subtask (at most subtasks)
  double background = 0.05;    // mass of each transition row spread evenly over all columns
  double task_switch = 0.02;   // mass of each task row spread evenly over all tasks
  bool listed_switches = true; // also list one random task switch per (subtask, task) with extra mass
  double confusion = 0.05;     // of both observation channels
  std::uint64_t seed = 1;
};

dbn::TaskModel make_synthetic_model(const SyntheticSpec& spec);

}  // namespace taskrec::testing

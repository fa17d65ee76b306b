#pragma once
// Plots of a run's events (the JSON lines `taskrec --events FILE` writes): the task probabilities over the
// slices, the predicted next subtasks, and the stage timings of the final `stats` event. Host-side: reads
// the whole file, allocates, throws PlotInputError naming the file and the line,
// PlotOutputError when an output cannot be written.
#include <stdexcept>
#include <string>
#include <vector>

namespace taskrec::tools {

struct PlotInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The plots' folder or a PNG could not be written (taskrec-plot exits 1, not 2).
struct PlotOutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct EventPlotsReport {
  std::vector<std::string> written;  // the PNG files, in order
  std::size_t lines = 0, steps = 0;
  bool stats = false;
  std::vector<std::pair<std::string, std::size_t>> other_types;  // event types read but not plotted
};

// Reads `events_path`, writes the PNGs into `out_dir` (created when missing). A line that is not a JSON
// object with a string `type`, or a step/stats event without its fields, throws.
EventPlotsReport plot_events(const std::string& events_path, const std::string& out_dir);

}  // namespace taskrec::tools

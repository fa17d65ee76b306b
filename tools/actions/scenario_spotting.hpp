#pragma once
// The gesture models on the scenarios the runtime plays (config/scenarios/*.yaml): the
// simulator's default person performs each script (noise-free joints, as SimKitchen gives them), the
// runtime's gesture stage spots the gestures, and the script is the truth: spotting as in the simulated
// protocol (tools/actions/sim_gesture_eval.hpp), and each script step classified whole (final-state rule).
#include <string>
#include <vector>

#include "algo/actions/spotter.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "tools/actions/sim_gesture_eval.hpp"

namespace taskrec::tools {

struct ScenarioSpotting {
  std::string path;
  SpotCounts spotting;
  RateCount segmented;  // non-rest steps and rest steps, classified whole
  std::vector<actions::GestureEvent> events;  // as the stage reported them
};

// Throws std::runtime_error naming the file for a scenario that cannot be read, or models the stage refuses.
std::vector<ScenarioSpotting> evaluate_scenarios(const io::GestureConfig& config, const std::vector<std::string>& paths);

}  // namespace taskrec::tools

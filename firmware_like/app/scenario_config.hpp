#pragma once
// The simulator's side of the configuration, for the app's backend selection and the tools (the loop links
// no simulator). Reads a scenario of the simulated kitchen (config/scenarios/*.yaml documents the format): the script of
// gestures, the seed, the sensor noise and the faults to inject. Start-up code; errors name file and line.
#include <string>
#include <vector>

#include "firmware_like/io/runtime_config.hpp"
#include "hal/fake/kitchen.hpp"
#include "hal/fake/scenario.hpp"

namespace taskrec::io {

// The simulated kitchen seen from the configuration's table camera (`sim:`).
hal::sim::KitchenLayout sim_layout(const RuntimeConfig& config);

bool load_scenario(const std::string& path, hal::sim::Scenario& out, std::string& error);
bool scenario_from_text(const std::string& text, const std::string& file, hal::sim::Scenario& out,
                        std::string& error);
// The scenario's `task` (when given) must be one of the model's tasks, or its summary and tests would
// compare the recognised task with a name that can never be recognised.
bool check_scenario_task(const hal::sim::Scenario& scenario, const std::vector<std::string>& task_names,
                         const std::string& scenario_file, const std::string& model_file, std::string& error);

}  // namespace taskrec::io

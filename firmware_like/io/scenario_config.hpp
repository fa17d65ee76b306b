#pragma once
// Reads a scenario of the simulated kitchen (config/scenarios/*.yaml documents the format): the script of
// gestures, the seed, the sensor noise and the faults to inject. Start-up code; errors name file and line.
#include <string>

#include "hal/fake/scenario.hpp"

namespace taskrec::io {

bool load_scenario(const std::string& path, hal::sim::Scenario& out, std::string& error);
bool scenario_from_text(const std::string& text, const std::string& file, hal::sim::Scenario& out,
                        std::string& error);

}  // namespace taskrec::io

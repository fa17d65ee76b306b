#pragma once
// Helpers of the depth-skeleton tests: the runtime configuration and a scenario of config/scenarios.
#include <doctest/doctest.h>

#include <string>

#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/io/scenario_config.hpp"

#ifndef TASKREC_SOURCE_DIR
#error "TASKREC_SOURCE_DIR must be defined"
#endif

namespace taskrec::testing {

inline io::RuntimeConfig body_config() {
  io::RuntimeConfig c;
  std::string error;
  REQUIRE_MESSAGE(io::load_runtime_config(std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml", c, error), error);
  return c;
}

inline hal::sim::Scenario body_scenario(const std::string& name) {
  hal::sim::Scenario s;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name, s, error), error);
  return s;
}

}  // namespace taskrec::testing

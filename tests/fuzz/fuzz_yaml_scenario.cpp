// A scenario of the simulated kitchen (config/scenarios/*.yaml; taskrec --scenario).
#include "firmware_like/app/scenario_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::load_file<taskrec::hal::sim::Scenario>("scenario.yaml", data, size, taskrec::io::load_scenario);
}

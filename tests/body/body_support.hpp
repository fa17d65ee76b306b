#pragma once
// Helpers of the depth-skeleton tests: a scenario of config/scenarios, and a camera on which the person
// enters after the first frames (the empty kitchen before: the background the tracker learns).
#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tests/hal/test_support.hpp"

namespace taskrec::testing {

inline hal::sim::Scenario body_scenario(const std::string& name) {
  hal::sim::Scenario s;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name, s, error), error);
  return s;
}

// The simulator's frames, numbers and clock unchanged, except that frames [0, empty_frames) show `empty`
// (the empty kitchen) instead: the person walks in at frame `empty_frames`.
class EnterAfter final : public hal::RgbdCamera {
 public:
  EnterAfter(hal::SimKitchen& sim, std::vector<std::uint16_t> empty, std::uint64_t empty_frames)
      : sim_(sim), empty_(std::move(empty)), empty_frames_(empty_frames) {}
  hal::HalStatus open() override { return sim_.open(); }
  hal::HalStatus grab(hal::RgbdFrame& f) override {
    const hal::HalStatus s = sim_.grab(f);
    if (s == hal::HalStatus::kOk && f.number < empty_frames_) {
      std::memcpy(f.depth_mm, empty_.data(), empty_.size() * sizeof(std::uint16_t));
    }
    return s;
  }
  void close() override {}
  const char* last_error() const override { return sim_.last_error(); }
  const char* name() const override { return "sim, person enters late"; }

 private:
  hal::SimKitchen& sim_;
  std::vector<std::uint16_t> empty_;
  std::uint64_t empty_frames_;
};

}  // namespace taskrec::testing

// The HAL contract against the simulator and the replay backend (the libfreenect backend runs the same
// suite in test_freenect.cpp, through fakenect).
#include <doctest/doctest.h>

#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tests/hal/contract.hpp"
#include "tests/hal/test_support.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

void record_sim(const std::string& dir, std::size_t frames) { testing::record_sim(dir, frames, true); }

TEST_CASE("HAL contract: the simulated kitchen") {
  const auto config = testing::default_config();
  const auto scenario = testing::short_scenario();
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);
  testing::ContractExpectations e;
  e.frames = static_cast<std::size_t>(scenario.total_frames());
  e.end = hal::HalStatus::kEndOfStream;
  testing::check_camera_contract(sim, config.kinect, e, [&](std::size_t k) {
    clock.wait_until(static_cast<std::int64_t>(k) * config.frame_period_us);
  });
}

TEST_CASE("HAL contract: replay of a simulator recording") {
  TempDir dir("contract-replay");
  record_sim(dir.str(), 12);
  const auto config = testing::default_config();
  hal::VirtualClock clock;
  hal::ReplayRecording replay(dir.str(), config.kinect, &clock);
  testing::ContractExpectations e;
  e.frames = 12;
  testing::check_camera_contract(replay, config.kinect, e, [&](std::size_t k) {
    clock.wait_until(static_cast<std::int64_t>(k) * config.frame_period_us);
  });
  CHECK(replay.has_skeleton());
  CHECK(replay.has_truth());
  CHECK(replay.disparity_registered());
}

TEST_CASE("HAL contract: replay of the real NYU Kinect frame") {
  TempDir dir("contract-nyu");
  if (!testing::nyu_folder(dir)) {
    MESSAGE("skipped: ", testing::shared_data("nyu_fakenect_raw_frame"), " is absent");
    return;
  }
  const auto config = testing::default_config();
  hal::ReplayRecording replay(dir.str(), config.kinect, nullptr);
  testing::ContractExpectations e;
  e.frames = 1;
  e.median_mm_lo = 2500;  // a basement seen from a few metres: the raw median 985 is about 3.27 m
  e.median_mm_hi = 4000;
  testing::check_camera_contract(replay, config.kinect, e, [](std::size_t) {});
}

// hal::DepthSkeletonSource: the depth-only skeleton as the HAL's skeleton source around a camera. The camera
// here shows the empty kitchen for the first frames (the learned background), then the simulated person.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hal/common/clocks.hpp"
#include "hal/common/depth_skeleton_source.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tests/body/body_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;


TEST_CASE("depth skeleton source: learns the empty scene, then tracks the person the camera shows") {
  const auto config = testing::default_config();
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  std::vector<std::uint16_t> empty;
  tools::render_empty_kitchen(config, scenario, 11, empty);
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, config.sim);
  testing::EnterAfter camera(sim, empty, 3);
  hal::DepthSkeletonSource source(camera, hal::depth_skeleton_config(config.kinect), 3);
  REQUIRE(source.open() == hal::HalStatus::kOk);
  hal::FrameBuffers b;
  b.allocate();
  hal::RgbdFrame f = b.view();
  hal::Skeleton s, truth;
  std::int64_t n = 0;
  const auto next = [&] { clock.wait_until(n++ * config.frame_period_us); };
  for (int k = 0; k < 3; ++k) {
    next();
    REQUIRE(source.grab(f) == hal::HalStatus::kOk);
    CHECK(source.read(f.number, s) == hal::HalStatus::kOk);
    CHECK_FALSE(s.tracked);  // the background frames: nobody tracked, no fault either
  }
  CHECK_FALSE(source.learning());
  std::size_t left_near = 0, frames = 0;
  for (int k = 0; k < 40; ++k) {
    next();
    REQUIRE(source.grab(f) == hal::HalStatus::kOk);
    REQUIRE(source.read(f.number, s) == hal::HalStatus::kOk);
    CHECK(s.frame == f.number);
    CHECK(s.tracked);
    REQUIRE(sim.read(f.number, truth) == hal::HalStatus::kOk);
    const auto& e = s[hal::Joint::kLeftHand];
    const auto& t = truth[hal::Joint::kLeftHand];
    left_near += e.confidence > 0 && std::hypot(e.x - t.x, e.y - t.y, e.z - t.z) < 0.10f;
    ++frames;
  }
  // Frames 3 to 42 are `start` and `rest`: the left hand waves beside the body, in view.
  CHECK(left_near >= 36);
  // A second read of the same frame gives the same joints; another frame number is no frame.
  hal::Skeleton again;
  REQUIRE(source.read(f.number, again) == hal::HalStatus::kOk);
  CHECK(again.joints[0].x == s.joints[0].x);
  CHECK(source.read(f.number + 1, again) == hal::HalStatus::kNoFrame);
  CHECK(std::strlen(source.last_error()) > 0);
}

// No heap allocation per frame: a counting operator new (firmware_like/alloc_counter.cpp) around
// learn_background() and track() on simulated frames, after configure().
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "algo/body/depth_skeleton.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tests/body/body_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

TEST_CASE("depth skeleton: learn_background and track allocate nothing per frame") {
  const auto config = testing::default_config();
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  std::vector<std::uint16_t> empty;
  tools::render_empty_kitchen(config, scenario, 3, empty);
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::FrameBuffers b;
  b.allocate();
  hal::RgbdFrame f = b.view();
  body::DepthSkeleton t;
  REQUIRE(t.configure(tools::skeleton_config(config), 640, 480) == body::BodyStatus::kOk);
  body::Skeleton s;
  std::size_t tracked = 0, allocations = 0;
  for (std::uint64_t n = 0; n < 300; n += 10) {
    clock.wait_until(static_cast<std::int64_t>(n) * config.frame_period_us);
    REQUIRE(sim.grab(f) == hal::HalStatus::kOk);
    const std::size_t before = allocation_count();
    t.learn_background(empty.data(), 640, 480);
    tracked += t.track(f.depth_mm, 640, 480, s) == body::BodyStatus::kOk;
    allocations += allocation_count() - before;
  }
  CHECK(tracked == 30);
  CHECK(allocations == 0);
  // The counter counts: a copy of the frame allocates.
  const std::size_t mark = allocation_count();
  std::vector<std::uint16_t> copy = empty;
  CHECK(allocation_count() - mark == 1);
}

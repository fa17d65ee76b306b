// The depth-only skeleton in the loop: firmware_like's Runtime on a camera without a skeleton source (as the
// libfreenect backend, which has none), its depth_skeleton stage finding the joints, on simulated
// frames where the person enters after the background frames. The skeleton stage reports no fault, the
// last frame's skeleton is tracked near the truth, and nothing allocates after start() (the counting
// operator new of firmware_like/alloc_counter.cpp).
#include <doctest/doctest.h>

#include <cmath>

#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "tests/body/body_support.hpp"
#include "tests/loop/loop_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

TEST_CASE("depth skeleton stage in the loop: no skeleton faults, tracked joints, no allocation after start") {
  io::RuntimeConfig config = testing::oracle_config();
  config.background_frames = 5;
  const auto scenario = testing::short_scenario();
  std::vector<std::uint16_t> empty;
  tools::render_empty_kitchen(config, scenario, 21, empty);
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  testing::EnterAfter camera(sim, empty, 5);
  REQUIRE(camera.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(8 << 20);
  loop::HalSet set{&camera, nullptr, nullptr, &clock, &perf, &sink, nullptr};
  set.skeleton_from_depth = true;
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.allocation_count = allocation_count;
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, &testing::kitchen_model(), set, ro, error), error);
  rt.start();
  rt.run();
  rt.finish(0.0);
  CHECK(rt.frames() == sim.total_frames());
  CHECK(rt.fault_count(loop::Fault::kSkeletonMissing) == 0);
  CHECK(rt.fault_count(loop::Fault::kSkeletonInvalid) == 0);
  CHECK(rt.allocations_after_start() == 0);
  // The last frame's skeleton, as the loop holds it, against the simulator's truth.
  const hal::Skeleton& s = rt.skeleton();
  hal::Skeleton truth;
  REQUIRE(sim.read(s.frame, truth) == hal::HalStatus::kOk);
  CHECK(s.tracked);
  const auto& e = s[hal::Joint::kLeftHand];
  const auto& t = truth[hal::Joint::kLeftHand];
  CHECK(e.confidence > 0);
  CHECK(std::hypot(e.x - t.x, e.y - t.y, e.z - t.z) < 0.10);
}

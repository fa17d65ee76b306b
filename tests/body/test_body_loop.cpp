// The depth-only skeleton in the loop: firmware_like's Runtime with hal::DepthSkeletonSource as both its
// camera and its skeleton source (as for the libfreenect backend, which has no skeleton), on simulated
// frames where the person enters after the background frames. The skeleton stage reports no fault, the
// last frame's skeleton is tracked near the truth, and nothing allocates after start() (the counting
// operator new of firmware_like/alloc_counter.cpp).
#include <doctest/doctest.h>

#include <cmath>

#include "firmware_like/alloc_counter.hpp"
#include "hal/common/depth_skeleton_source.hpp"
#include "tests/body/body_support.hpp"
#include "tests/loop/loop_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

TEST_CASE("depth skeleton source in the loop: no skeleton faults, tracked joints, no allocation after start") {
  const io::RuntimeConfig config = testing::oracle_config();
  const auto scenario = testing::short_scenario();
  std::vector<std::uint16_t> empty;
  tools::render_empty_kitchen(config, scenario, 21, empty);
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, config.sim);
  testing::EnterAfter camera(sim, empty, 5);
  hal::DepthSkeletonSource body(camera, hal::depth_skeleton_config(config.kinect), 5);
  REQUIRE(body.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(8 << 20);
  loop::HalSet set{&body, &body, nullptr, &clock, &perf, &sink, nullptr};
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

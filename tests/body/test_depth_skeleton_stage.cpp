// The depth_skeleton stage: the depth-only skeleton as a stage of the loop, for a HAL without a skeleton
// source (HalSet::skeleton_from_depth). The camera here shows the empty kitchen for the first frames (the
// learned background), then the simulated person; the joints are compared with the simulator's truth.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/loop/runtime.hpp"
#include "hal/common/clocks.hpp"
#include "hal/common/event_sinks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tests/body/body_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

namespace {

const loop::StageReport* stage_named(const loop::Runtime& rt, const std::string& name) {
  for (std::size_t k = 0; k < rt.stage_count(); ++k) {
    if (name == rt.stage(k).name) return &rt.stage(k);
  }
  return nullptr;
}

// A HAL of one camera and no skeleton source: the loop finds the joints in the depth.
loop::HalSet depth_only(hal::RgbdCamera& camera, hal::Clock& clock, const hal::PerfCounter& perf,
                        hal::EventSink& sink) {
  loop::HalSet set;
  set.camera = &camera;
  set.clock = &clock;
  set.perf = &perf;
  set.sink = &sink;
  set.skeleton_from_depth = true;
  return set;
}

}  // namespace

TEST_CASE("depth skeleton stage: learns the empty scene, then tracks the person the camera shows") {
  io::RuntimeConfig config = testing::default_config();
  config.background_frames = 3;
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  std::vector<std::uint16_t> empty;
  tools::render_empty_kitchen(config, scenario, 11, empty);
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  testing::EnterAfter camera(sim, empty, 3);
  REQUIRE(camera.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(8 << 20);
  const loop::HalSet set = depth_only(camera, clock, perf, sink);
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.max_cycles = 43;
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, nullptr, set, ro, error), error);
  rt.start();
  for (int k = 0; k < 3; ++k) {
    REQUIRE(rt.cycle());
    CHECK(rt.skeleton_ok());
    CHECK_FALSE(rt.skeleton().tracked);  // the background frames: nobody tracked, no fault either
  }
  std::size_t left_near = 0;
  hal::Skeleton truth;
  for (int k = 0; k < 40; ++k) {
    rt.cycle();
    REQUIRE(rt.skeleton_ok());
    const hal::Skeleton& s = rt.skeleton();
    CHECK(s.frame == rt.frame().number);
    CHECK(s.tracked);
    REQUIRE(sim.read(s.frame, truth) == hal::HalStatus::kOk);
    const auto& e = s[hal::Joint::kLeftHand];
    const auto& t = truth[hal::Joint::kLeftHand];
    left_near += e.confidence > 0 && std::hypot(e.x - t.x, e.y - t.y, e.z - t.z) < 0.10f;
  }
  // Frames 3 to 42 are `start` and `rest`: the left hand waves beside the body, in view.
  CHECK(left_near >= 36);
  CHECK(rt.fault_count(loop::Fault::kSkeletonMissing) == 0);
  // Its own row of the stage table, timed on its own, apart from the skeleton stage's check.
  const loop::StageReport* depth = stage_named(rt, "depth_skeleton");
  const loop::StageReport* check = stage_named(rt, "skeleton");
  REQUIRE(depth);
  REQUIRE(check);
  CHECK(depth->enabled);
  CHECK(depth->timing.count() == 43);
  CHECK(check->timing.count() == 43);
}

TEST_CASE("depth skeleton stage: a stage table without it is refused when the HAL has no skeleton source") {
  io::RuntimeConfig config = testing::default_config();
  std::vector<io::StageSetting> rows;
  for (const auto& row : config.stages) {
    if (row.name != "depth_skeleton") rows.push_back(row);
  }
  config.stages = rows;
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  hal::MemoryEventSink sink(1 << 20);
  const loop::HalSet set = depth_only(sim, clock, perf, sink);
  loop::Runtime rt;
  std::string error;
  CHECK_FALSE(rt.init(config, nullptr, set, loop::RuntimeOptions{}, error));
  CHECK(error.find("depth_skeleton") != std::string::npos);
}

// The loop: recordings are golden files (record, replay, replay again: the same events byte for byte),
// injected faults are counted and reported without losing the rate or a sequence number, and the stage
// table's timing counts a forced overrun exactly once.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "tests/loop/loop_support.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

TEST_CASE("record a simulated scenario, replay it twice: byte-identical events") {
  TempDir dir("golden");
  const auto live = testing::run_sim(testing::short_scenario(), dir.str());
  const auto first = testing::run_replay(dir.str());
  const auto second = testing::run_replay(dir.str());
  testing::check_seq(live.events);
  testing::check_seq(first.events);
  CHECK(first.frames == live.frames);
  CHECK(testing::without_stats(first.events) == testing::without_stats(second.events));
  // The replay gives exactly the live run's events: depth digests, skeletons, truth, DBN steps.
  CHECK(testing::without_stats(first.events) == testing::without_stats(live.events));
  CHECK(testing::count(live.events, "\"type\":\"step\"") == 4);
  CHECK(testing::count(live.events, "\"perception\":\"oracle\"") >= 4);
  CHECK(live.faults == first.faults);
}

namespace {

std::size_t fault(const testing::LoopRun& r, loop::Fault f) { return r.faults[static_cast<std::size_t>(f)]; }

}  // namespace

TEST_CASE("injected faults: each counted and reported, the rate kept, no sequence number lost") {
  const auto scenario = testing::short_scenario(
      "faults:\n"
      "  - frame: 30\n    kind: drop\n    frames: 2\n"
      "  - frame: 40\n    kind: freeze_timestamp\n"
      "  - frame: 50\n    kind: zero_depth\n"
      "  - frame: 60\n    kind: out_of_range\n"
      "  - frame: 70\n    kind: nan_skeleton\n"
      "  - frame: 80\n    kind: vanish\n    frames: 5\n");
  const auto r = testing::run_sim(scenario);
  testing::check_seq(r.events);
  // The rate: one cycle per frame period whatever happened, until the scenario's end.
  CHECK(r.cycles == scenario.total_frames() + 1);
  CHECK(r.frames == scenario.total_frames() - 2 - 5);
  CHECK(fault(r, loop::Fault::kFrameMissing) == 2);
  CHECK(fault(r, loop::Fault::kDeviceLost) == 5);
  CHECK(fault(r, loop::Fault::kStalled) == 1);  // 5 silent frames = 167 ms > the 100 ms watchdog
  CHECK(fault(r, loop::Fault::kFrozenTimestamp) == 1);
  CHECK(fault(r, loop::Fault::kZeroDepth) == 1);
  CHECK(fault(r, loop::Fault::kDepthOutOfRange) == 1);
  CHECK(fault(r, loop::Fault::kSkeletonInvalid) == 1);
  CHECK(fault(r, loop::Fault::kEventLost) == 0);
  CHECK(fault(r, loop::Fault::kFrameGap) == 0);  // the drops are missing cycles, not counted twice
  // Each as an event, with a message that says what happened.
  CHECK(testing::count(r.events, "\"fault\":\"frame_missing\"") == 2);
  CHECK(r.events.find("frame 30 did not arrive (injected drop)") != std::string::npos);
  CHECK(r.events.find("\"fault\":\"device_lost\",\"status\":\"device_lost\",\"message\":\"sim: the device "
                      "vanished at frame 80") != std::string::npos);
  CHECK(r.events.find("frame 40: device timestamp") != std::string::npos);
  CHECK(r.events.find("frame 50: every depth pixel is no reading") != std::string::npos);
  CHECK(r.events.find("frame 60: 10240 disparity values above 11 bits") != std::string::npos);
  CHECK(r.events.find("frame 70: joint right_hand is not finite") != std::string::npos);
  // The stats event counts the same.
  const auto last = testing::lines(r.events).back();
  CHECK(last.find("\"faults\":12,") != std::string::npos);
  CHECK(last.find("\"fault_counts\":{\"frame_missing\":2,\"stalled\":1,\"device_lost\":5,") != std::string::npos);
  // The task DBN still gets every slice: the subtasks are found by change, not by a frame that may be lost.
  CHECK(testing::count(r.events, "\"type\":\"step\"") == 4);
}

TEST_CASE("a broken recording: truncated and missing files are faults, the replay goes on") {
  TempDir dir("broken");
  const auto live = testing::run_sim(testing::short_scenario(), dir.str());
  // Truncate frame 10's depth file and delete frame 20's colour file.
  std::vector<std::string> index;
  {
    std::ifstream in(dir / "INDEX.txt");
    for (std::string l; std::getline(in, l);) index.push_back(l);
  }
  const auto named = [&](char type, int frame) {
    int seen = -1;
    for (const auto& l : index) {
      if (l[0] == type && ++seen == frame) return dir / l;
    }
    FAIL("no such file");
    return std::string();
  };
  std::filesystem::resize_file(named('d', 10), 5000);
  std::filesystem::remove(named('r', 20));
  const auto r = testing::run_replay(dir.str());
  testing::check_seq(r.events);
  CHECK(fault(r, loop::Fault::kCorruptFile) == 1);
  CHECK(fault(r, loop::Fault::kMissingFile) == 1);
  CHECK(r.frames == live.frames - 2);
  CHECK(r.cycles == live.cycles);
  CHECK(r.events.find("truncated: 4983 bytes of depth data, expected 614400") != std::string::npos);
  CHECK(r.events.find("No such file or directory") != std::string::npos);
}

namespace {

// A performance counter a test drives: every reading advances 10 us, except reading number `slow`
// (from 1), which advances `slow_us`.
struct ScriptedPerf final : hal::PerfCounter {
  mutable std::int64_t t = 0;
  mutable std::uint64_t calls = 0;
  std::uint64_t slow = 0;
  std::int64_t slow_us = 0;
  std::int64_t now_ns() const override {
    ++calls;
    t += (calls == slow ? slow_us : 10) * 1000;
    return t;
  }
};

}  // namespace

TEST_CASE("a forced overrun is counted exactly once, against the stage that overran") {
  const auto config = testing::oracle_config();
  const auto scenario = testing::short_scenario();
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(1 << 20);
  ScriptedPerf perf;
  // Per cycle: the cycle's first reading, two per enabled stage (grab, check, skeleton, oracle_perception,
  // frame_event: record is off), the last reading: 12. Reading 12 * 3 + 3 ends cycle 3's grab.
  perf.slow = 12 * 3 + 3;
  perf.slow_us = 9000;  // grab's budget is 8000 us
  loop::HalSet set{&sim, &sim, &sim, &clock, &perf, &sink, nullptr};
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.max_cycles = 6;
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, &testing::kitchen_model(), set, ro, error), error);
  rt.start();
  rt.run();
  CHECK(rt.cycles() == 6);
  CHECK(rt.overruns_total() == 1);
  REQUIRE(std::string(rt.stage(0).name) == "grab");
  CHECK(rt.stage(0).timing.overruns() == 1);
  CHECK(rt.stage(0).timing.max_us() == doctest::Approx(9000));
  CHECK(rt.stage(1).timing.max_us() == doctest::Approx(10));
  CHECK(rt.cycle_timing().overruns() == 0);  // 9.1 ms is within the 33.3 ms period
  CHECK(rt.cycle_timing().percentile(0.5) == 110);  // 11 steps of 10 us from the cycle's first reading to its last
  rt.finish(0.0);
  const auto last = testing::lines(sink.text()).back();
  CHECK(last.find("\"overruns\":1,") != std::string::npos);
  CHECK(last.find("\"grab\":{\"enabled\":true,\"divider\":1,\"budget_us\":8000,\"runs\":6,\"overruns\":1,") !=
        std::string::npos);
}

TEST_CASE("the stage table comes from the config: dividers, unknown stages refused with file and line") {
  auto config = testing::oracle_config();
  REQUIRE(config.stages[3].name == "skeleton");
  config.stages[3].divider = 3;  // skeleton every third cycle
  const auto scenario = testing::short_scenario();
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(1 << 20);
  loop::HalSet set{&sim, &sim, &sim, &clock, &perf, &sink, nullptr};
  loop::RuntimeOptions ro;
  ro.max_cycles = 9;
  std::string error;
  {
    loop::Runtime rt;
    REQUIRE_MESSAGE(rt.init(config, &testing::kitchen_model(), set, ro, error), error);
    rt.start();
    rt.run();
    CHECK(rt.stage(0).timing.count() == 9);
    CHECK(std::string(rt.stage(3).name) == "skeleton");
    CHECK(rt.stage(3).timing.count() == 3);
  }
  {
    auto no_grab = config;
    no_grab.stages.erase(no_grab.stages.begin());
    loop::RuntimeOptions forever;
    loop::Runtime rt;
    CHECK_FALSE(rt.init(no_grab, &testing::kitchen_model(), set, forever, error));
    CHECK(error.find("the stage table has no `grab` stage with a camera") != std::string::npos);
  }
  config.stages[1].name = "segment_objects";
  loop::Runtime rt;
  CHECK_FALSE(rt.init(config, &testing::kitchen_model(), set, ro, error));
  CHECK(error.find("runtime.yaml:") != std::string::npos);
  CHECK(error.find(": unknown stage `segment_objects` (the loop has: grab, grab_person, check, depth_skeleton, skeleton, "
                   "gestures, objects, objects_clusters, objects_person, recognize, track, task, oracle_perception, "
                   "record, frame_event)") != std::string::npos);
}

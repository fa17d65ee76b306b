// No allocation after start(): a whole scenario through every stage (recording included) and its replay,
// counted by the replacing operator new of firmware_like/alloc_counter.cpp.
#include <doctest/doctest.h>

#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;

TEST_CASE("zero allocations after start(): simulation with recording, then replay") {
  testing::TempDir dir("alloc");
  const auto scenario = testing::short_scenario(
      "faults:\n  - frame: 30\n    kind: drop\n  - frame: 50\n    kind: zero_depth\n  - frame: 70\n    kind: vanish\n"
      "    frames: 4\n");
  const std::size_t before = allocation_count();
  const auto live = testing::run_sim(scenario, dir.str(), &allocation_count);
  CHECK(allocation_count() > before);  // the counter counts: init() allocates
  CHECK(live.frames > 100);
  CHECK(live.allocations_after_start == 0);
  // The stats event says so too.
  CHECK(testing::lines(live.events).back().find("\"allocations_after_start\":0,") != std::string::npos);
  const auto replay = testing::run_replay(dir.str(), &allocation_count);
  CHECK(replay.frames == live.frames);
  CHECK(replay.allocations_after_start == 0);
}

TEST_CASE("zero allocations after start(): a whole scenario with real perception, recorded, then replayed") {
  testing::TempDir dir("alloc-real");
  hal::sim::Scenario scenario;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/prepare_tea_1.yaml",
                                    scenario, error), error);
  const auto config = testing::default_config();
  const auto live = testing::run_sim(scenario, dir.str(), &allocation_count, config);
  CHECK(live.frames == scenario.total_frames());
  CHECK(live.allocations_after_start == 0);
  // Every perception stage really ran: segmentations, gestures, tracking, DBN steps.
  CHECK(testing::count(live.events, "\"type\":\"objects\"") >= 2);
  CHECK(testing::count(live.events, "\"type\":\"action\"") >= 4);
  CHECK(testing::count(live.events, "\"type\":\"tracked\"") >= 30);
  CHECK(testing::count(live.events, "\"type\":\"step\"") >= 4);
  const auto replay = testing::run_replay(dir.str(), &allocation_count, config);
  CHECK(replay.frames == live.frames);
  CHECK(replay.allocations_after_start == 0);
  // A recorded scenario replayed gives the same events (byte for byte, but for the measured timings).
  CHECK(testing::without_stats(replay.events) == testing::without_stats(live.events));
}

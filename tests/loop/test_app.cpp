// The `taskrec` binary's body: options, configuration errors, a run end to end with its events file.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

#include "firmware_like/app/taskrec_app.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;

namespace {

int run(const std::vector<std::string>& args, std::string& out, std::string& err) {
  return testing::run_app(args, out, err);
}

}  // namespace

TEST_CASE("taskrec: help, and bad options are refused with exit 2") {
  std::string out, err;
  CHECK(run({"--help"}, out, err) == 0);
  CHECK(out.find("--hal sim|kinect|replay") != std::string::npos);
  CHECK(run({"--bogus"}, out, err) == 2);
  CHECK(err.find("unknown option `--bogus`") != std::string::npos);
  CHECK(run({"--frames", "many"}, out, err) == 2);
  CHECK(err.find("--frames many: expected a number of cycles") != std::string::npos);
  CHECK(run({"--hal", "webcam"}, out, err) == 2);
  CHECK(run({"--hal", "replay"}, out, err) == 2);
  CHECK(err.find("--hal replay needs --replay DIR") != std::string::npos);
  CHECK(run({"--config", "/nonexistent/runtime.yaml"}, out, err) == 2);
  CHECK(err.find("/nonexistent/runtime.yaml") != std::string::npos);
  CHECK(run({"--replay", "/nonexistent/recording"}, out, err) == 2);
  CHECK(err.find("/nonexistent/recording/INDEX.txt: cannot open") != std::string::npos);
}

TEST_CASE("taskrec: a bad config or scenario names its file and line") {
  testing::TempDir dir("app");
  const std::string cfg = testing::read_text(std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml");
  std::string bad = cfg;
  bad.replace(bad.find("frame_period_us: 33333"), 22, "frame_period_us: fast");
  std::ofstream(dir / "runtime.yaml") << bad;
  std::string out, err;
  CHECK(run({"--config", dir / "runtime.yaml"}, out, err) == 2);
  CHECK(err.find(dir / "runtime.yaml") != std::string::npos);
  CHECK(err.find("`frame_period_us` must be an integer, found `fast`") != std::string::npos);
  std::string inside = cfg;
  inside.replace(inside.find("camera_position_m: [0.0, 0.0, 1.45]"), 35, "camera_position_m: [0.0, 1.2, 1.45]");
  std::ofstream(dir / "inside.yaml") << inside;
  CHECK(run({"--config", dir / "inside.yaml"}, out, err) == 2);
  CHECK(err.find("must stand at least 0.3 m in front of the table") != std::string::npos);
  std::string crop = cfg;
  crop.replace(crop.find("workspace_max_m: [0.9, 1.0, 1.9]"), 32, "workspace_max_m: [0.9, -2.0, 1.9]");
  std::ofstream(dir / "crop.yaml") << crop;
  CHECK(run({"--config", dir / "crop.yaml"}, out, err) == 2);
  CHECK(err.find("`workspace_min_m` must be below `workspace_max_m`") != std::string::npos);
  std::string models = cfg;
  models.replace(models.find("gestures: gestures.yaml"), 23, "gestures: missing.yaml ");
  models.replace(models.find("model: kitchen.yaml"), 19, "model: " + std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml");
  std::ofstream(dir / "models.yaml") << models;
  CHECK(run({"--config", dir / "models.yaml", "--scenario",
             std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/prepare_tea_1.yaml"},
            out, err) == 2);
  CHECK_MESSAGE(err.find(dir / "missing.yaml") != std::string::npos, err);
  std::ofstream(dir / "s.yaml") << "name: s\nscript: [rest, take cup, take pear]\n";
  CHECK(run({"--scenario", dir / "s.yaml", "--fast"}, out, err) == 2);
  CHECK(err.find(dir / "s.yaml" + ":2: take while holding cup") != std::string::npos);
}

TEST_CASE("taskrec --budget-report: each stage's p99 share of the period, and the cycle without the camera") {
  std::string out, err;
  REQUIRE_MESSAGE(run({"--fast", "--frames", "10", "--budget-report"}, out, err) == 0, err);
  const std::size_t budget = out.find("  budget (p99, share of the 33333 us period): grab ");
  REQUIRE(budget != std::string::npos);
  CHECK(out.find(", objects ", budget) != std::string::npos);
  const std::size_t without = out.find("  cycle without the camera's grab (the simulator's rendering): p50 ");
  REQUIRE(without != std::string::npos);
  // Its p99 is the cycle's less the grab's time in each cycle: at most the whole cycle's p99.
  const auto number_after = [&](const std::string& key, std::size_t from) {
    const std::size_t at = out.find(key, from);
    REQUIRE(at != std::string::npos);
    return std::stoll(out.substr(at + key.size()));
  };
  const long long cycle_p99 = number_after(", p99 ", out.find("  cycle p50 "));
  const long long without_p99 = number_after(", p99 ", without);
  CHECK(without_p99 <= cycle_p99);
  REQUIRE(run({"--fast", "--frames", "10"}, out, err) == 0);
  CHECK(out.find("budget (p99") == std::string::npos);
}

TEST_CASE("taskrec: a simulated run writes its events, the last being stats, and a summary") {
  testing::TempDir dir("app-run");
  std::ofstream(dir / "s.yaml") << "name: s\nseed: 3\nscript: [start 10, point 10, take cup 20, release cup 20, "
                                   "point 10, take tea_box 20, release tea_box 20]\n";
  std::string out, err;
  REQUIRE_MESSAGE(run({"--scenario", dir / "s.yaml", "--fast", "--events", dir / "e.jsonl", "--record", dir / "rec"},
                      out, err) == 0,
                  err);
  CHECK(out.find("task (recognised gestures and objects)") != std::string::npos);
  CHECK(out.find("observations: ") != std::string::npos);
  CHECK(out.find("frames 110 of 111 cycles, 0 faults") != std::string::npos);
  const std::string events = testing::read_text(dir / "e.jsonl");
  testing::check_seq(events);
  const auto last = testing::lines(events).back();
  for (const char* key : {"\"type\":\"stats\"", "\"frames\":110", "\"faults\":0", "\"overruns\":",
                          "\"allocations_after_start\":null", "\"cycle_us\":{\"p50\":", "\"p99\":", "\"max\":",
                          "\"stages\":{\"grab\":", "\"wall_s\":", "\"perception\":\"real\"",
                          "\"spotted\":", "\"segmentations\":", "\"observations\":", "\"inferred\":"}) {
    CHECK_MESSAGE(last.find(key) != std::string::npos, key);
  }
  // The recording replays through the binary with the same events.
  REQUIRE_MESSAGE(run({"--replay", dir / "rec", "--fast", "--events", dir / "r.jsonl"}, out, err) == 0, err);
  CHECK(testing::without_stats(testing::read_text(dir / "r.jsonl")) == testing::without_stats(events));
}

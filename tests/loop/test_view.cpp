// The live view and --out: the picture shows the frame the loop saw, and the binary writes its snapshots,
// events and plots where it says.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "firmware_like/app/live_view.hpp"
#include "firmware_like/app/taskrec_app.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;

TEST_CASE("live view: the colour panel is the frame the loop saw and no reading is black in the depth panel") {
  const auto config = testing::default_config();
  hal::sim::Scenario scenario;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/prepare_tea_1.yaml",
                                    scenario, error), error);
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(8 << 20);
  loop::HalSet set{&sim, &sim, &sim, &clock, &perf, &sink, nullptr};
  loop::Runtime rt;
  REQUIRE_MESSAGE(rt.init(config, &testing::kitchen_model(), set, loop::RuntimeOptions{}, error), error);
  rt.start();
  for (int k = 0; k < 40; ++k) rt.cycle();
  REQUIRE(rt.frame_ok());
  app::LiveView view;
  cv::Mat img;
  view.draw(rt, img);
  REQUIRE(img.cols == 2 * static_cast<int>(hal::kWidth));
  REQUIRE(img.rows > static_cast<int>(hal::kHeight));
  const hal::RgbdFrame& f = rt.frame();
  // Bottom rows of the colour panel: the floor, under no overlay. RGB in the frame, BGR in the picture.
  int same = 0, zero_black = 0, zeros = 0;
  for (int y = 440; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * hal::kWidth + static_cast<std::size_t>(x);
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      same += p[2] == f.rgb[3 * i] && p[1] == f.rgb[3 * i + 1] && p[0] == f.rgb[3 * i + 2];
    }
  }
  CHECK(same == 40 * 640);
  for (int y = 30; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * hal::kWidth + static_cast<std::size_t>(x);
      if (f.depth_mm[i] != 0) continue;
      ++zeros;
      zero_black += img.at<cv::Vec3b>(y, 640 + x) == cv::Vec3b(0, 0, 0);
    }
  }
  // The skeleton is drawn over the depth panel too, so a few no-reading pixels may be covered.
  CHECK(zeros > 100);
  CHECK(zero_black > zeros * 95 / 100);
}

TEST_CASE("taskrec --out and --snapshot: events, three plots and a snapshot every N frames") {
  testing::TempDir dir("view-run");
  std::ostringstream o, e;
  // The README's main command with a snapshot every 250 frames: frames 0, 250 and 500 of 646.
  const int rc = app::run_taskrec({"--fast", "--out", dir / "out", "--snapshot", dir / "snap", "--snapshot-every",
                                   "250"},
                                  o, e, nullptr);
  REQUIRE_MESSAGE(rc == 0, e.str());
  const std::string out = o.str();
  CHECK(out.find("view: 3 snapshots") != std::string::npos);
  for (const char* name : {"view_000000.png", "view_000250.png", "view_000500.png"}) {
    CHECK_FALSE(cv::imread((std::filesystem::path(dir / "snap") / name).string()).empty());
  }
  CHECK(std::filesystem::exists(std::filesystem::path(dir / "out") / "events.jsonl"));
  for (const char* name : {"task_probability.png", "predicted_subtasks.png", "stage_timing.png"}) {
    const auto p = std::filesystem::path(dir / "out") / "plots" / name;
    CHECK_MESSAGE(std::filesystem::exists(p), p.string());
    CHECK(out.find(p.string()) != std::string::npos);
  }
  std::ostringstream o2, e2;
  CHECK(app::run_taskrec({"--snapshot-every", "0"}, o2, e2, nullptr) == 2);
  CHECK(e2.str().find("--snapshot-every 0: expected a number of frames") != std::string::npos);
}

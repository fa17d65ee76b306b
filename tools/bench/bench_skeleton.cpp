// The `skeleton` suite: the depth-only skeleton (algo/body/depth_skeleton.hpp), track() per frame on simulated
// frames of prepare_tea_1 (every 5th frame of the scenario rendered once, the empty kitchen learned first,
// tracked in order, round and round) and on the real Skeltrack frames from ../shared/data when present;
// median and 90th percentile microseconds and heap allocations per frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "algo/body/depth_skeleton.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tools/bench/bench.hpp"
#include "tools/body/sim_check.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

namespace taskrec::bench {

namespace {

using clock_type = std::chrono::steady_clock;

void measure(const Options& o, const char* name, body::DepthSkeleton& t, const std::vector<std::vector<std::uint16_t>>& frames,
             bool reset_each) {
  body::Skeleton s;
  std::vector<double> us;
  us.reserve(1 << 16);
  std::size_t allocations = 0, calls = 0, tracked = 0;
  for (const auto& f : frames) t.track(f.data(), 640, 480, s);  // warm-up
  const auto start = clock_type::now();
  for (std::size_t k = 0; us.size() < 40 || (std::chrono::duration<double>(clock_type::now() - start).count() < o.seconds &&
                                             us.size() < (1u << 16));
       ++k) {
    const auto& f = frames[k % frames.size()];
    if (reset_each) t.reset();
    const std::size_t before = allocation_count();
    const auto a = clock_type::now();
    tracked += t.track(f.data(), 640, 480, s) == body::BodyStatus::kOk;
    const auto b = clock_type::now();
    allocations += allocation_count() - before;
    ++calls;
    us.push_back(std::chrono::duration<double, std::micro>(b - a).count());
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2], p90 = sorted[sorted.size() * 9 / 10], worst = sorted.back();
  const double best = sorted.front();
  const double per_frame = static_cast<double>(allocations) / static_cast<double>(calls);
  if (o.json) {
    std::printf("{\"suite\":\"skeleton\",\"case\":\"%s\",\"frames\":%zu,\"calls\":%zu,\"tracked\":%zu,\"us_per_frame\":%.1f,"
                "\"min_us\":%.1f,\"p90_us\":%.1f,\"max_us\":%.1f,\"allocations_per_frame\":%.3g}\n",
                name, frames.size(), calls, tracked, median, best, p90, worst, per_frame);
  } else {
    std::printf("%-28s %6zu frames %7zu calls  %8.1f us median  %8.1f us min  %8.1f us p90  %8.1f us max  %.3g allocations per frame\n",
                name, frames.size(), calls, median, best, p90, worst, per_frame);
  }
  std::fflush(stdout);
}

}  // namespace

int run_skeleton(const Options& o) {
  io::RuntimeConfig config;
  std::string error;
  if (!io::load_runtime_config(std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml", config, error)) {
    std::cerr << "taskrec-bench skeleton: " << error << "\n";
    return 2;
  }
  hal::sim::Scenario scenario;
  if (!io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/prepare_tea_1.yaml", scenario, error)) {
    std::cerr << "taskrec-bench skeleton: " << error << "\n";
    return 2;
  }
  // The scenario's frames, every 5th, rendered once.
  std::vector<std::vector<std::uint16_t>> frames;
  {
    hal::VirtualClock clock;
    hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
    if (sim.open() != hal::HalStatus::kOk) {
      std::cerr << "taskrec-bench skeleton: " << sim.last_error() << "\n";
      return 2;
    }
    hal::FrameBuffers b;
    b.allocate();
    hal::RgbdFrame f = b.view();
    for (std::uint64_t n = 0; n < sim.total_frames(); n += 5) {
      clock.wait_until(static_cast<std::int64_t>(n) * config.frame_period_us);
      if (sim.grab(f) == hal::HalStatus::kOk) frames.push_back(b.depth_mm);
    }
  }
  body::DepthSkeleton t;
  if (t.configure(tools::skeleton_config(config), 640, 480) != body::BodyStatus::kOk) {
    std::cerr << "taskrec-bench skeleton: the settings were refused\n";
    return 2;
  }
  std::vector<std::uint16_t> empty;
  for (std::uint64_t k = 0; k < 5; ++k) {
    tools::render_empty_kitchen(config, scenario, 1000000 + k, empty);
    t.learn_background(empty.data(), 640, 480);
  }
  if (!o.json) std::printf("track() per frame, 640x480 depth, step %zu\n", t.config().step);
  measure(o, "sim prepare_tea_1", t, frames, false);

  // The real frames, each alone (reset before each: unrelated frames).
  const char* env = std::getenv("TASKREC_SHARED_DATA");
  const std::string data = env && *env ? std::string(env) : std::string(TASKREC_SOURCE_DIR) + "/../shared/data";
  const std::string dir = data + "/skeltrack_user_depth";
  if (!std::filesystem::is_directory(dir)) {
    std::cerr << "taskrec-bench: skeleton: " << dir << " is absent: no real frames measured\n";
    return 0;
  }
  std::vector<std::vector<std::uint16_t>> real;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".png") continue;
    const cv::Mat d = cv::imread(e.path().string(), cv::IMREAD_ANYDEPTH);
    if (d.type() != CV_16UC1 || d.cols != 640 || d.rows != 480) continue;
    const cv::Mat c = d.isContinuous() ? d : d.clone();
    real.emplace_back(c.ptr<std::uint16_t>(), c.ptr<std::uint16_t>() + 640 * 480);
  }
  if (real.empty()) return 0;
  body::DepthSkeletonConfig c;
  c.fx = 594.21f, c.fy = 591.04f, c.cx = 339.5f, c.cy = 242.7f;  // the Kinect's depth camera
  body::DepthSkeleton r;
  if (r.configure(c, 640, 480) != body::BodyStatus::kOk) return 2;
  measure(o, "skeltrack_user_depth", r, real, true);
  return 0;
}

}  // namespace taskrec::bench

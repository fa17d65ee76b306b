// taskrec-sim-snapshot [--scenario FILE] [--config FILE] --frame N [--frame M ...] --out FILE.png
// Renders frames of a simulated scenario and writes, for each, the colour image beside the depth image
// (near = bright, no reading = black) with the skeleton's joints marked: what the simulator gives the loop.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "hal/common/clocks.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tools/common/cli_args.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

using namespace taskrec;

int main(int argc, char** argv) {
  std::string config_path = std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml";
  std::string scenario_path, out;
  std::vector<long> frames;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      if (a == "--scenario" && k + 1 < argc) scenario_path = argv[++k];
      else if (a == "--config" && k + 1 < argc) config_path = argv[++k];
      else if (a == "--frame" && k + 1 < argc)
        frames.push_back(static_cast<long>(tools::count_option(a, argv[++k], 0, 1000000, "a frame number in [0, 1000000]")));
      else if (a == "--out" && k + 1 < argc) out = argv[++k];
      else {
        std::cerr << "usage: taskrec-sim-snapshot [--scenario FILE] [--config FILE] --frame N [--frame M ...] "
                     "--out FILE.png\n";
        return tools::kExitBadInput;
      }
    }
  } catch (const tools::UsageError& e) {
    std::cerr << "taskrec-sim-snapshot: " << e.what() << "\n";
    return tools::kExitBadInput;
  }
  if (frames.empty() || out.empty()) {
    std::cerr << "taskrec-sim-snapshot: needs --frame and --out\n";
    return tools::kExitBadInput;
  }
  std::string out_error;
  if (!tools::check_image_output(out, out_error)) {
    std::cerr << "taskrec-sim-snapshot: --out " << out_error << "\n";
    return tools::kExitBadInput;
  }
  io::RuntimeConfig config;
  std::string error;
  if (!io::load_runtime_config(config_path, config, error)) {
    std::cerr << "taskrec-sim-snapshot: " << error << "\n";
    return 2;
  }
  hal::sim::Scenario scenario;
  if (!io::load_scenario(scenario_path.empty() ? config.scenario : scenario_path, scenario, error)) {
    std::cerr << "taskrec-sim-snapshot: " << error << "\n";
    return 2;
  }
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  if (sim.open() != hal::HalStatus::kOk) {
    std::cerr << "taskrec-sim-snapshot: " << sim.last_error() << "\n";
    return 2;
  }
  hal::FrameBuffers b;
  b.allocate();
  auto f = b.view();
  std::vector<cv::Mat> rows;
  for (long n : frames) {
    clock.wait_until(n * config.frame_period_us);
    if (sim.grab(f) != hal::HalStatus::kOk) {
      std::cerr << "taskrec-sim-snapshot: frame " << n << ": " << sim.last_error() << "\n";
      return 2;
    }
    cv::Mat rgb(480, 640, CV_8UC3, b.rgb.data()), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat depth(480, 640, CV_16UC1, b.depth_mm.data()), grey(480, 640, CV_8UC1);
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        const int d = depth.at<std::uint16_t>(v, u);
        grey.at<std::uint8_t>(v, u) = d == 0 ? 0 : static_cast<std::uint8_t>(std::max(20, 255 - (d - 800) * 235 / 2600));
      }
    }
    cv::Mat depth_bgr;
    cv::cvtColor(grey, depth_bgr, cv::COLOR_GRAY2BGR);
    hal::Skeleton s;
    hal::GroundTruth g;
    sim.read(f.number, s);
    sim.truth(f.number, g);
    for (const auto& j : s.joints) {
      const cv::Point p(static_cast<int>(config.kinect.rgb.fx * j.x / j.z + config.kinect.rgb.cx),
                        static_cast<int>(config.kinect.rgb.fy * j.y / j.z + config.kinect.rgb.cy));
      cv::circle(bgr, p, 5, cv::Scalar(0, 255, 255), 2);
      cv::circle(depth_bgr, p, 5, cv::Scalar(0, 200, 255), 2);
    }
    std::string label = "frame " + std::to_string(n) + ": " + hal::kGestureNames[static_cast<int>(g.gesture)];
    if (g.gesture_object >= 0) label.append(" ").append(sim.object_name(static_cast<std::size_t>(g.gesture_object)));
    if (g.in_hand >= 0) label.append(", in hand: ").append(sim.object_name(static_cast<std::size_t>(g.in_hand)));
    cv::putText(bgr, label, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 2);
    cv::Mat row;
    cv::hconcat(bgr, depth_bgr, row);
    rows.push_back(row);
  }
  cv::Mat all;
  cv::vconcat(rows, all);
  bool written = false;
  try {
    written = cv::imwrite(out, all);
  } catch (const cv::Exception& e) {
    std::cerr << "taskrec-sim-snapshot: cannot write " << out << ": " << hal::excerpt(e.what(), 200) << "\n";
    return tools::kExitOutputFailed;
  }
  if (!written) {
    std::cerr << "taskrec-sim-snapshot: cannot write " << out << "\n";
    return tools::kExitOutputFailed;
  }
  return 0;
}

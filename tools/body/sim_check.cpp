#include "tools/body/sim_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "firmware_like/app/scenario_config.hpp"
#include "hal/common/clocks.hpp"
#include "firmware_like/stages/depth_skeleton_stage.hpp"
#include "hal/fake/renderer.hpp"
#include "hal/fake/sim_kitchen.hpp"

namespace taskrec::tools {

void render_empty_kitchen(const io::RuntimeConfig& config, const hal::sim::Scenario& scenario,
                          std::uint64_t noise_frame, std::vector<std::uint16_t>& depth_mm) {
  hal::sim::Renderer renderer;
  const hal::sim::BodySpec body;
  renderer.init(config.kinect, io::sim_layout(config), body, scenario);
  hal::sim::Pose pose;
  // Everybody behind the back wall, where the wall hides them; every object at home.
  const hal::sim::Vec3 away{0.0f, io::sim_layout(config).wall_y + 20.0f, 1.0f};
  pose.right_hand = pose.left_hand = pose.right_elbow = pose.left_elbow = pose.torso = away;
  pose.right_shoulder = pose.left_shoulder = pose.neck = pose.hip = pose.head = away;
  for (std::size_t o = 0; o < hal::sim::kKitchenObjects; ++o) {
    pose.object_centre[o] = hal::sim::object_home(o, io::sim_layout(config));
  }
  pose.held = -1;
  hal::FrameBuffers b;
  b.allocate();
  hal::RgbdFrame f = b.view();
  renderer.render(pose, noise_frame, f);
  depth_mm = b.depth_mm;
}

body::DepthSkeletonConfig skeleton_config(const io::RuntimeConfig& config) {
  return loop::depth_skeleton_config(config.kinect);
}

namespace {

float distance(const body::JointEstimate& a, const hal::JointSample& b) {
  const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

float quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

bool check_on_scenario(const io::RuntimeConfig& config, const hal::sim::Scenario& scenario,
                       const body::DepthSkeletonConfig& settings, std::size_t background_frames, SimCheck& out,
                       std::string& error, const FrameObserver& each) {
  out = SimCheck{};
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  if (sim.open() != hal::HalStatus::kOk) {
    error = sim.last_error();
    return false;
  }
  body::DepthSkeleton tracker;
  if (tracker.configure(settings, hal::kWidth, hal::kHeight) != body::BodyStatus::kOk) {
    error = "depth skeleton: a setting is out of its range";
    return false;
  }
  std::vector<std::uint16_t> empty;
  for (std::size_t k = 0; k < background_frames; ++k) {
    // Noise of frames the scenario never reaches, so that the background is not the frames' own noise.
    render_empty_kitchen(config, scenario, 1000000 + k, empty);
    tracker.learn_background(empty.data(), hal::kWidth, hal::kHeight);
  }
  hal::FrameBuffers b;
  b.allocate();
  hal::RgbdFrame f = b.view();
  hal::Skeleton truth;
  hal::GroundTruth gt;
  body::Skeleton est;
  constexpr float kTolerance = 0.10f;
  for (std::uint64_t n = 0; n < sim.total_frames(); ++n) {
    clock.wait_until(static_cast<std::int64_t>(n) * config.frame_period_us);
    if (sim.grab(f) != hal::HalStatus::kOk) continue;
    if (sim.read(f.number, truth) != hal::HalStatus::kOk) continue;
    if (sim.truth(f.number, gt) != hal::HalStatus::kOk) continue;
    ++out.frames;
    const bool empty_handed = gt.in_hand < 0;
    out.empty_handed += empty_handed;
    const auto t0 = std::chrono::steady_clock::now();
    const body::BodyStatus s = tracker.track(f.depth_mm, hal::kWidth, hal::kHeight, est);
    out.track_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (each) each(f.number, f.depth_mm, tracker, est, truth);
    SimCheck::FrameRecord rec;
    rec.frame = f.number;
    rec.in_hand = gt.in_hand;
    if (s == body::BodyStatus::kOk) {
      for (std::size_t j = 0; j < hal::kJoints; ++j) {
        if (est.joints[j].confidence > 0) rec.error_m[j] = distance(est.joints[j], truth.joints[j]);
      }
      rec.torso_delta_m[0] = est.joints[body::kTorso].x - truth.joints[body::kTorso].x;
      rec.torso_delta_m[1] = est.joints[body::kTorso].y - truth.joints[body::kTorso].y;
      rec.torso_delta_m[2] = est.joints[body::kTorso].z - truth.joints[body::kTorso].z;
    }
    out.per_frame.push_back(rec);
    if (s != body::BodyStatus::kOk) continue;
    ++out.tracked;
    out.torso_error_m.push_back(distance(est.joints[body::kTorso], truth.joints[body::kTorso]));
    float e[2] = {1e9f, 1e9f}, swapped[2] = {1e9f, 1e9f};
    for (std::size_t h = 0; h < 2; ++h) {
      const auto& j = est.joints[h];
      if (j.confidence <= 0) continue;
      e[h] = distance(j, truth.joints[h]);
      swapped[h] = distance(j, truth.joints[1 - h]);
      out.hand_error_m.push_back(e[h]);
      const auto& el = est.joints[h + 2];
      if (el.confidence > 0) out.elbow_error_m.push_back(distance(el, truth.joints[h + 2]));
    }
    out.right_10cm += e[0] <= kTolerance;
    out.left_10cm += e[1] <= kTolerance;
    out.both_hands_10cm += e[0] <= kTolerance && e[1] <= kTolerance;
    out.empty_handed_both_10cm += empty_handed && e[0] <= kTolerance && e[1] <= kTolerance;
    out.both_hands_10cm_any_side += (e[0] <= kTolerance && e[1] <= kTolerance) ||
                                    (swapped[0] <= kTolerance && swapped[1] <= kTolerance);
  }
  return true;
}

}  // namespace taskrec::tools

#pragma once
// The depth-only skeleton against the simulator's ground truth: every frame of a scenario rendered by
// hal::SimKitchen, the tracker run on its depth, its joints compared with the true ones. Shared by
// taskrec-depth-skeleton --scenario and tests/body. Host-side code: it allocates and reads files.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "algo/body/depth_skeleton.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "hal/frame.hpp"
#include "hal/fake/scenario.hpp"

namespace taskrec::tools {

struct SimCheck {
  std::size_t frames = 0;          // frames of the scenario that arrived
  std::size_t tracked = 0;         // of which the tracker found a person
  std::size_t both_hands_10cm = 0; // both hands measured and each within 10 cm of the truth
  std::size_t right_10cm = 0, left_10cm = 0;
  std::size_t both_hands_10cm_any_side = 0;  // the same with left and right ignored (labelling errors apart)
  std::size_t empty_handed = 0;              // frames in which the person holds no object
  std::size_t empty_handed_both_10cm = 0;    // of which both hands within 10 cm
  std::vector<float> hand_error_m;   // per measured hand, metres
  std::vector<float> elbow_error_m;  // per measured elbow
  std::vector<float> torso_error_m;  // per tracked frame
  std::vector<double> track_us;      // time of each track() call, microseconds
  struct FrameRecord {
    std::uint64_t frame = 0;
    float error_m[5] = {-1, -1, -1, -1, -1};  // per joint (hal::Joint order), -1 not measured
    float torso_delta_m[3] = {0, 0, 0};       // estimate - truth
    int in_hand = -1;                         // the object the person holds, -1 none
  };
  std::vector<FrameRecord> per_frame;
  double share() const { return frames ? static_cast<double>(both_hands_10cm) / static_cast<double>(frames) : 0; }
};

// The empty kitchen of `scenario` (objects at home, nobody there) as the Kinect sees it: the frame that
// DepthSkeleton::learn_background() is given before the person comes in. `noise_frame` picks the noise.
void render_empty_kitchen(const io::RuntimeConfig& config, const hal::sim::Scenario& scenario,
                          std::uint64_t noise_frame, std::vector<std::uint16_t>& depth_mm);

// The tracker's settings for the configuration's colour camera (depth_mm is registered to it).
body::DepthSkeletonConfig skeleton_config(const io::RuntimeConfig& config);

// Runs the scenario; `background_frames` empty-kitchen frames are learned first (0: none). False, with
// `error`, when the scenario cannot run.
// `each` (may be empty) sees every tracked frame: its depth, the tracker, its estimate and the truth.
using FrameObserver = std::function<void(std::uint64_t frame, const std::uint16_t* depth_mm,
                                         const body::DepthSkeleton& tracker, const body::Skeleton& estimate,
                                         const hal::Skeleton& truth)>;
bool check_on_scenario(const io::RuntimeConfig& config, const hal::sim::Scenario& scenario,
                       const body::DepthSkeletonConfig& settings, std::size_t background_frames, SimCheck& out,
                       std::string& error, const FrameObserver& each = {});

float quantile(std::vector<float> v, double q);

}  // namespace taskrec::tools

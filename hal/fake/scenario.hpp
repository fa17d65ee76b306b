#pragma once
// A scenario: what the simulated person does, gesture by gesture, and which faults the simulator injects.
// firmware_like/app/scenario_config.hpp reads it from config/scenarios/*.yaml.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "algo/capacity.hpp"
#include "hal/fake/kitchen.hpp"
#include "hal/ground_truth.hpp"

namespace taskrec::hal::sim {

struct ScriptStep {
  Gesture gesture = Gesture::kRest;
  int object = -1;          // kObjects index for take / release / cut / pour, -1 otherwise
  std::uint32_t frames = 30;  // duration at the loop's frame rate
};

enum class FaultKind : std::uint8_t {
  kDrop,             // no frame arrives at this cycle
  kFreezeTimestamp,  // the frame carries the previous frame's timestamps
  kZeroDepth,        // every depth pixel reads 0 (no reading)
  kOutOfRange,       // disparity values above 11 bits in part of the image
  kNanSkeleton,      // the skeleton's joints are NaN
  kVanish,           // the device disappears for `frames` cycles, then comes back
};
inline constexpr const char* kFaultKindNames[] = {"drop", "freeze_timestamp", "zero_depth",
                                                  "out_of_range", "nan_skeleton", "vanish"};

struct InjectedFault {
  std::uint64_t frame = 0;
  FaultKind kind = FaultKind::kDrop;
  std::uint32_t frames = 1;  // how many consecutive frames it lasts
};

struct Scenario {
  std::string name = "unnamed";
  std::string expected_task;  // the task the script performs (for summaries and tests), may be empty
  std::uint64_t seed = 1;
  std::size_t steps = 0;
  std::array<ScriptStep, capacity::kMaxScriptGestures> script{};
  std::size_t faults = 0;
  std::array<InjectedFault, capacity::kMaxInjectedFaults> fault{};
  // Noise model (Khoshelham and Elberink 2012: sigma_z from about 1.5 mm at 0.5 m to 4 cm at 5 m, growing
  // with z^2): sigma = noise_a + noise_b z^2. Defaults fit those two figures.
  float noise_a_m = 0.0011f;
  float noise_b_per_m = 0.00156f;
  float edge_dropout = 0.6f;          // probability that a pixel on a depth edge reads nothing
  float edge_threshold = 0.04f;       // a depth edge: neighbours differ by more than this fraction of z
  // Objects the depth sensor hardly sees (the paper's knife: thin and shiny, the Kinect's speckle misses
  // it): each of their pixels reads nothing with probability hard_to_see_dropout.
  std::array<bool, kKitchenObjects> hard_to_see{};
  float hard_to_see_dropout = 1.0f;

  std::uint64_t total_frames() const {
    std::uint64_t n = 0;
    for (std::size_t k = 0; k < steps; ++k) n += script[k].frames;
    return n;
  }
};

// The default duration of each gesture in frames at 30 Hz: rest 1 s, take 1.5 s, and so on.
std::uint32_t default_gesture_frames(Gesture g);

}  // namespace taskrec::hal::sim

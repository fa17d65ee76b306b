#pragma once
// Simulated users performing the paper's eight gestures: the simulator's own person
// (hal/fake/choreography.hpp: hand paths by minimum jerk, elbows by inverse kinematics) driven by scripts
// of repeated gestures, so the gestures the models are trained on are the gestures of the scenarios.
// Users differ in
//   body size:  every BodySpec length scaled by `size` (shoulders, arms, heights);
//   speed:      every gesture's default duration divided by `speed`, and jittered per repetition;
//   style:      BodySpec::gesture_amplitude (cut strokes, start wave, point / stop reach), where they stand
//               and how high the table is (the reach paths change), which object a take / release acts on;
//   sensor:     seeded Gaussian noise on every joint coordinate (the Kinect's ~2 cm) and occasional
//               dropouts of a joint for a few frames (confidence 0, coordinates 0, as the Kinect reports).
// Host-side code: allocates, deterministic for a seed.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/frame.hpp"
#include "hal/ground_truth.hpp"

namespace taskrec::tools {

struct SimUser {
  std::uint64_t seed = 1;
  float size = 1.0f;          // body lengths scale, [0.8, 1.2]
  float speed = 1.0f;         // gesture durations are default / speed, [0.75, 1.35]
  float amplitude = 1.0f;     // BodySpec::gesture_amplitude, [0.8, 1.2]
  float stand_offset_m = 0;   // person_y offset from the default layout (how far behind the table)
  float table_offset_m = 0;   // table height offset
  float noise_sigma_m = 0.012f;      // per coordinate: 3-D RMS error sqrt(3) x 1.2 cm = 2.1 cm
  float dropout_per_frame = 0.004f;  // probability per joint and frame that the joint vanishes
  std::uint32_t dropout_max_frames = 8;  // a vanished joint comes back after 1..this many frames
};

// `count` users drawn from `seed`: user k's parameters are uniform in the ranges above.
std::vector<SimUser> make_sim_users(std::size_t count, std::uint64_t seed);

struct SimStep {
  hal::Gesture gesture = hal::Gesture::kRest;
  std::size_t start = 0;   // first frame of the step in the recording
  std::size_t frames = 0;
  bool instance = false;   // one of the counted repetitions (false: the idle rest between two of them)
};

struct SimRecording {
  std::vector<hal::Skeleton> skeleton;  // per frame, world metres (the features are invariant to the frame)
  std::vector<hal::Gesture> truth;      // per frame, the gesture the script performs
  std::vector<SimStep> steps;
};

// The user performs each of the eight gestures `repetitions` times: each repetition lists the eight in a
// seeded order that follows the scenarios' grammar (take an object from the rest pose, pour and cut in
// either order, release it; point, stop, start and rest anywhere between), and an idle rest of `idle_min`..`idle_max` frames separates every two gestures (none when
// idle_max is 0). At most 60 steps per script (hal/fake/scenario.hpp's kMaxScriptGestures is 128); more
// repetitions are simulated as several scripts in a row.
SimRecording simulate_user(const SimUser& user, std::size_t repetitions, std::size_t idle_min,
                           std::size_t idle_max);

}  // namespace taskrec::tools

#pragma once
// The data the stages share, one explicit struct read and written by name (docs/loop.md draws who reads and
// writes what). The first block is the cycle's own and is reset at the start of every cycle; the rest is the
// perception's state, carried from cycle to cycle. Fixed size, allocated once at init().
#include <cstdint>

#include "algo/actions/spotter.hpp"
#include "algo/hand/hand.hpp"
#include "algo/scene/scene.hpp"
#include "algo/static_vector.hpp"
#include "hal/frame.hpp"
#include "hal/ground_truth.hpp"
#include "hal/status.hpp"

namespace taskrec::loop {

// The frame's depth summary, computed by `check` for the frame event.
struct FrameDigest {
  std::uint32_t valid_pixels = 0;
  std::uint32_t digest = 0;  // a position-weighted sum of the depth: replays compare the pixels themselves
  std::uint64_t sum_mm = 0;
};

// The object the tracker follows in the right hand.
struct TrackedObject {
  bool active = false;
  Vec3 position;
  long label = -1;
  float p = 0;
  scene::ObjectRow row{};  // its class probabilities (the DBN's correction fed back)
  long scene_index = -1;   // its row in the scene (put back there when released), -1 none
};


// One observation the task stage gave the DBN: its frames, its labels (the model's, -1 unknown) and the DBN's
// corrected labels when it accepted it. Kept for scoring outside the loop (firmware_like/score/), which
// reads them between cycles; the loop itself never sees the truth they are compared with.
struct ObservationRecord {
  std::uint64_t frame = 0;  // the frame the observation was made at
  std::uint64_t start_frame = 0, end_frame = 0;
  long action = -1, object = -1;
  bool accepted = false;
  long corrected_action = -1, corrected_object = -1;
};

// The last kKept observation records, numbered from 0 in the order made.
struct ObservationLog {
  static constexpr std::size_t kKept = 64;
  void add(const ObservationRecord& r) { ring.put(count++) = r; }
  const ObservationRecord* at(std::uint64_t k) const { return ring.at(k); }
  Ring<ObservationRecord, kKept> ring;
  std::uint64_t count = 0;
};

struct CycleData {
  // --- this cycle (reset by the loop before the first stage) ---
  std::uint64_t cycle = 0;
  std::int64_t time_us = 0;      // the cycle's slot on the HAL clock (moved by grab on a time jump)
  bool time_jumped = false;      // grab: the frame's time jumped ahead and the cycle clock followed it
  bool ended = false;            // grab: the stream ended (the loop stops after this stage)
  hal::RgbdFrame frame;          // grab
  bool frame_ok = false;
  hal::HalStatus grab_status = hal::HalStatus::kOk;      // grab: the camera's status (record keeps its faults)
  std::uint64_t frames = 0;      // grab: frames so far
  hal::RgbdFrame person_frame;   // grab_person
  bool person_ok = false;
  FrameDigest digest;            // check
  hal::Skeleton skeleton;        // depth_skeleton (found in the depth) or skeleton (the HAL's); checked by skeleton
  bool skeleton_found = false;   // depth_skeleton: joints found in this cycle's depth, for skeleton to check
  bool skeleton_ok = false;      // skeleton: the joints are there and finite, in the table camera's frame
  hal::HalStatus skeleton_status = hal::HalStatus::kOk;  // skeleton: the source's; kCorrupt for non-finite joints
  std::uint8_t bad_joint = 0;    // skeleton: the first non-finite joint when skeleton_status is kCorrupt
  hal::GroundTruth truth;        // the simulator's, read by the first stage that needs it
  bool truth_ok = false;

  // --- carried between cycles ---
  std::int64_t clock_offset_us = 0;  // the cycle clock's shift from cycle * period after time jumps
  hand::History hand_history;    // gestures (the hand), track (the tracked object's position)
  hand::HandNow hand;            // gestures
  hand::RestDetector rest;       // gestures
  hand::HeldObject held;         // task (take, release, corrections), gestures (rest), objects (the check)
  bool has_pending = false;      // gestures -> task: a spotted gesture the DBN knows
  actions::GestureEvent pending{};
  int last_gesture = -1;         // gestures: the last spotted gesture and its end frame (the live view)
  std::uint64_t last_gesture_frame = 0;
  bool segment_requested = true; // gestures (point, rest) -> objects: the first cycle, then on request
  bool recognizing = false;      // objects -> recognize: a segmentation is being recognised
  bool segmented = false;        // objects -> recognize: it was finished this cycle (recognised from the next)
  scene::Scene scene;            // recognize: the last complete scene
  TrackedObject tracked;         // task (start, stop), track (position), recognize (renumbering)
  ObservationLog observed;       // task: every observation, for scoring outside the loop

  bool hand_full() const { return tracked.active || held.holding(); }
};

}  // namespace taskrec::loop

#pragma once
// What really happened in a frame: only the simulator knows it, and recordings of the simulator keep it
// (truth.txt beside the frames). Tests, the scoring of observations and the oracle-perception stage read
// it; real perception never does.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"

#include "hal/status.hpp"

namespace taskrec::hal {

// The paper's eight gestures, in its order.
enum class Gesture : std::uint8_t { kRest = 0, kTake, kRelease, kCut, kPour, kPoint, kStop, kStart };
inline constexpr std::size_t kGestures = 8;
inline constexpr const char* kGestureNames[kGestures] = {"rest", "take", "release", "cut",
                                                         "pour", "point", "stop", "start"};
// The index of `name` in kGestureNames, or -1.
int gesture_from_name(const char* name);

struct GroundTruth {
  std::uint64_t frame = 0;
  Gesture gesture = Gesture::kRest;
  int gesture_object = -1;   // the object the gesture acts on (scene object index), -1 for none
  int in_hand = -1;          // the object in the right hand, -1 for none
  // The current subtask: the last (action, object) gesture begun; action -1 before the first one.
  int subtask_action = -1;   // a Gesture value of take / release / cut / pour
  int subtask_object = -1;
  bool slice_end = false;    // this frame completes a subtask gesture: one DBN slice
  // Where the frame shows each scene object: a colour pixel near the middle of its visible part, and how
  // many pixels show it; view_pixels 0 when it is out of view, in the hand, or one the depth sensor hardly
  // sees. The simulator fills it for the frame it rendered last; recordings do not keep it (the recorder
  // turns it into objects.txt, docs/hal.md).
  std::array<std::int16_t, capacity::kMaxSceneObjects> view_u{}, view_v{};
  std::array<std::uint32_t, capacity::kMaxSceneObjects> view_pixels{};
};

class GroundTruthSource {
 public:
  virtual ~GroundTruthSource() = default;
  virtual HalStatus truth(std::uint64_t frame, GroundTruth& out) = 0;
  // Scene object names, indexed as GroundTruth's object fields.
  virtual std::size_t object_count() const = 0;
  virtual const char* object_name(std::size_t k) const = 0;
};

}  // namespace taskrec::hal

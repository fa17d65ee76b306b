#pragma once
// The person's motion: the scenario's gestures as hand paths (minimum-jerk between key points), elbows by
// two-link inverse kinematics, a lean over the table where the right arm alone would not reach, the taken
// object carried by the right hand until released. Pure function of
// the frame number: any frame can be computed alone, so a run is deterministic and seekable.
#include <array>
#include <cstdint>

#include "hal/fake/kitchen.hpp"
#include "hal/fake/scenario.hpp"
#include "hal/ground_truth.hpp"

namespace taskrec::hal::sim {

struct Pose {
  Vec3 right_hand, left_hand, right_elbow, left_elbow, torso;  // world metres
  Vec3 right_shoulder, left_shoulder, neck, hip, head;
  std::array<Vec3, kKitchenObjects> object_centre{};
  std::array<Frame3, kKitchenObjects> object_axes{};
  int held = -1;  // the object in the right hand (away from its home), -1 none
};

class Choreography {
 public:
  void init(const Scenario& scenario, const KitchenLayout& layout, const BodySpec& body);
  // The pose and the ground truth of `frame` (frames past the end hold the last pose).
  void at(std::uint64_t frame, Pose& pose, GroundTruth& truth) const;
  std::uint64_t total_frames() const { return total_; }
  Vec3 object_home(int k) const { return home_[static_cast<std::size_t>(k)]; }

 private:
  struct Segment {
    std::uint64_t start = 0;
    Vec3 right_from, left_from;  // where the hands are when the segment begins
    int held_at_start = -1;
    int last_action = -1, last_object = -1;  // the subtask before this segment
  };
  Vec3 right_hand(const Segment& seg, const ScriptStep& step, float s, float& tilt) const;
  Vec3 left_hand(const Segment& seg, const ScriptStep& step, float s) const;
  Vec3 grasp_point(int object) const;
  // How far the upper body leans (horizontally, m) for the right hand to reach `target`.
  float lean_towards(Vec3 shoulder, Vec3 target) const;

  const Scenario* scenario_ = nullptr;
  KitchenLayout layout_;
  BodySpec body_;
  std::array<Vec3, kKitchenObjects> home_{};
  std::array<Segment, capacity::kMaxScriptGestures> seg_{};
  std::uint64_t total_ = 0;
  Vec3 right_rest_, left_rest_, hold_;
};

}  // namespace taskrec::hal::sim

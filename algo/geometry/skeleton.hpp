#pragma once
// The one skeleton type of taskrec: the paper's five upper-body joints, as the HAL delivers them (the
// simulator, a recording, the depth-only tracker) and as the perception algorithms read them. Metres in the
// colour camera's frame (x right, y down, z forward).
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "algo/geometry/vec3.hpp"

namespace taskrec {

enum class Joint : std::uint8_t { kRightHand = 0, kLeftHand, kRightElbow, kLeftElbow, kTorso };
inline constexpr std::size_t kJoints = capacity::kSkeletonJoints;
inline constexpr const char* kJointNames[kJoints] = {"right_hand", "left_hand", "right_elbow", "left_elbow",
                                                     "torso"};

struct JointSample {
  float x = 0, y = 0, z = 0;  // metres
  float confidence = 0;       // [0, 1]; 0 = not tracked
  Vec3 position() const { return {x, y, z}; }
  bool seen() const { return confidence > 0; }
};

struct Skeleton {
  std::array<JointSample, kJoints> joints{};
  std::int64_t time_us = 0;   // on the HAL clock
  std::uint64_t frame = 0;    // the RgbdFrame::number it belongs to
  bool tracked = false;       // false: no person in view
  JointSample& operator[](Joint j) { return joints[static_cast<std::size_t>(j)]; }
  const JointSample& operator[](Joint j) const { return joints[static_cast<std::size_t>(j)]; }
};

}  // namespace taskrec

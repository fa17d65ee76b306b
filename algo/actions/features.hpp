#pragma once
// The invariant motion features of the Human Actions Recognition module (paper Section III-B, after
// Saveriano and Lee, RO-MAN 2013): per frame and tracked body part, one position feature and one
// orientation feature, both invariant to a roto-translation of the whole motion and to a uniform scaling.
//
// Body parts (docs/actions.md):
//   right hand, left hand:   position = speed of the hand relative to the torso / body scale;
//                            orientation = rotation angle of the forearm (elbow -> hand) between frames.
//   right elbow, left elbow: position = speed of the elbow relative to the torso / body scale;
//                            orientation = rotation angle of the upper bone (torso -> elbow) between frames.
//   torso:                   position = speed of the torso / body scale (crouching, bowing, kicking).
// Posture invariants of the current frame, added because speeds and rotation angles alone lose where the
// hands are (MSRC-12 cross-performer accuracy rose from about 50 % to 68 %, docs/actions.md):
//   the distance of each hand from the torso / body scale, the bend of each elbow (angle between the
//   torso -> elbow and elbow -> hand bones), the distance between the hands / body scale.
// Body scale: the mean of the two forearm lengths and the two torso-elbow distances of the frame.
// Speeds are per step between the two poses (body scales), angles in radians in [0, pi].
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "algo/geometry/vec3.hpp"

namespace taskrec::actions {

// Joint order: the paper's five joints, as hal::Joint orders them (algo/ does not include hal/).
enum class BodyJoint : std::uint8_t { kRightHand = 0, kLeftHand, kRightElbow, kLeftElbow, kTorso };
inline constexpr std::size_t kBodyJoints = capacity::kSkeletonJoints;

// A joint position in double: the gesture features and their smoother compute in double.
using Point3 = Vec3d;

// One skeleton: positions in metres in any right-handed frame; a joint with `tracked[j] == false` is
// missing (not seen, NaN, or zero from the sensor).
struct BodyPose {
  std::array<Point3, kBodyJoints> joint{};
  std::array<bool, kBodyJoints> tracked{};
};

// Feature layout: [pos RH, ori RH, pos LH, ori LH, pos RE, ori RE, pos LE, ori LE, pos torso,
//                  |RH - torso|, |LH - torso|, bend R elbow, bend L elbow, |RH - LH|].
inline constexpr std::size_t kMotionOnlyFeatures = 9;  // the first 9 measure motion (0 for a still pose)
inline constexpr std::size_t kMotionFeatures = 16;
static_assert(kMotionFeatures <= capacity::kMaxFeatureDims, "features exceed kMaxFeatureDims");

enum class FeatureStatus : std::uint8_t {
  kOk = 0,
  kNoPrevious,     // the first frame, or the frame after a gap: no motion can be measured yet
  kMissingJoint,   // a joint untracked or not finite in this or the previous frame
  kDegenerateBody, // the body scale is (nearly) zero: joints on top of each other
};

struct MotionFeatures {
  std::array<double, kMotionFeatures> value{};
  FeatureStatus status = FeatureStatus::kNoPrevious;
  bool ok() const { return status == FeatureStatus::kOk; }
};

// The body scale of a pose (metres); 0 when a joint it needs is missing.
double body_scale(const BodyPose& pose);

// Features of the motion from `previous` to `current` (pure: no state).
MotionFeatures motion_features(const BodyPose& previous, const BodyPose& current);

// A causal moving average of each joint over the last `frames` frames in which it was tracked without a
// gap (the Kinect's joints jitter by about 2 cm from frame to frame; five frames cut that by sqrt(5) at a
// delay of two frames). A joint missing now stays missing (nothing is invented), and after a gap its
// average starts again from its first new sample. No allocation.
class PoseSmoother {
 public:
  // frames in [1, kMaxSmoothingFrames]; 1 passes the poses through. Out of range: clamped.
  void configure(std::size_t frames);
  void reset();
  BodyPose push(const BodyPose& pose);
  std::size_t frames() const { return frames_; }

 private:
  std::size_t frames_ = 1;
  std::array<std::array<Point3, capacity::kMaxSmoothingFrames>, kBodyJoints> ring_{};
  std::array<std::size_t, kBodyJoints> valid_{};  // samples in a row, up to frames_
  std::size_t next_ = 0;
};

// Streams poses into features: keeps the last valid pose. No allocation.
class MotionFeatureStream {
 public:
  // Motion is measured between a frame and the one `kLag` frames before it: at 30 Hz a one-frame step of a
  // hand is about the Kinect's 2 cm noise, three frames (0.1 s) are well above it.
  static constexpr std::size_t kLag = 3;

  // The features of this frame; after a frame with a missing joint the next one reports kNoPrevious.
  MotionFeatures push(const BodyPose& pose);
  void reset() { count_ = 0; }

 private:
  std::array<BodyPose, kLag> history_{};  // ring of the last kLag valid poses
  std::size_t next_ = 0;
  std::size_t count_ = 0;               // valid poses in a row, up to kLag
};

}  // namespace taskrec::actions

// The invariant motion features: the same motion rotated, translated and uniformly scaled gives the same
// features; missing, NaN and degenerate joints give a status, not numbers.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "algo/actions/features.hpp"

using namespace taskrec::actions;

namespace {

// A synthetic arm motion: both arms swing, the torso sways, frame k of n.
BodyPose pose_at(int k) {
  const double t = 0.1 * k;
  BodyPose p;
  p.joint[4] = {0.02 * std::sin(t), 0.01 * t, 2.0};                        // torso
  p.joint[2] = {p.joint[4].x + 0.2, p.joint[4].y + 0.25 - 0.05 * t, 2.0 + 0.03 * t};  // right elbow
  p.joint[3] = {p.joint[4].x - 0.2, p.joint[4].y + 0.25, 2.0};             // left elbow
  p.joint[0] = {p.joint[2].x + 0.25 * std::cos(t), p.joint[2].y + 0.25 * std::sin(t), p.joint[2].z + 0.05 * t};
  p.joint[1] = {p.joint[3].x - 0.1 * std::sin(2 * t), p.joint[3].y - 0.24, p.joint[3].z + 0.07 * std::cos(t)};
  p.tracked.fill(true);
  return p;
}

// x -> s R x + c, R a rotation about an arbitrary axis.
BodyPose transform(const BodyPose& in, double scale, const Point3& shift) {
  // R from a unit quaternion (w, x, y, z), normalised below.
  double w = 0.7, qx = 0.3, qy = -0.5, qz = 0.4;
  const double n = std::sqrt(w * w + qx * qx + qy * qy + qz * qz);
  w /= n; qx /= n; qy /= n; qz /= n;
  const double R[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * w), 2 * (qx * qz + qy * w)},
                          {2 * (qx * qy + qz * w), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * w)},
                          {2 * (qx * qz - qy * w), 2 * (qy * qz + qx * w), 1 - 2 * (qx * qx + qy * qy)}};
  BodyPose out = in;
  for (std::size_t j = 0; j < kBodyJoints; ++j) {
    const Point3& p = in.joint[j];
    out.joint[j] = {scale * (R[0][0] * p.x + R[0][1] * p.y + R[0][2] * p.z) + shift.x,
                    scale * (R[1][0] * p.x + R[1][1] * p.y + R[1][2] * p.z) + shift.y,
                    scale * (R[2][0] * p.x + R[2][1] * p.y + R[2][2] * p.z) + shift.z};
  }
  return out;
}

}  // namespace

TEST_CASE("motion features are invariant to rotation, translation and uniform scaling") {
  for (int k = 1; k < 30; ++k) {
    const MotionFeatures a = motion_features(pose_at(k - 1), pose_at(k));
    REQUIRE(a.ok());
    for (double s : {0.5, 1.0, 1.7}) {
      const MotionFeatures b =
          motion_features(transform(pose_at(k - 1), s, {1.5, -0.3, 4.0}), transform(pose_at(k), s, {1.5, -0.3, 4.0}));
      REQUIRE(b.ok());
      for (std::size_t d = 0; d < kMotionFeatures; ++d) CHECK(b.value[d] == doctest::Approx(a.value[d]).epsilon(1e-9));
    }
  }
}

TEST_CASE("motion features measure the motion: a still pose gives zeros and a faster one larger speeds") {
  const MotionFeatures still = motion_features(pose_at(5), pose_at(5));
  REQUIRE(still.ok());
  for (std::size_t d = 0; d < kMotionOnlyFeatures; ++d) CHECK(still.value[d] == doctest::Approx(0.0));
  // The posture features do not need motion: the right hand's distance from the torso, in body scales.
  const BodyPose p = pose_at(5);
  const double dx = p.joint[0].x - p.joint[4].x, dy = p.joint[0].y - p.joint[4].y, dz = p.joint[0].z - p.joint[4].z;
  CHECK(still.value[9] == doctest::Approx(std::sqrt(dx * dx + dy * dy + dz * dz) / body_scale(p)));
  const MotionFeatures slow = motion_features(pose_at(5), pose_at(6));
  const MotionFeatures fast = motion_features(pose_at(5), pose_at(8));
  CHECK(fast.value[0] > slow.value[0]);  // right hand speed
  CHECK(fast.value[1] > slow.value[1]);  // forearm rotation
  // The right forearm turns by 0.1 rad a frame in its own plane plus a small tilt: the angle is about 0.1.
  CHECK(slow.value[1] == doctest::Approx(0.1).epsilon(0.1));
  // A non-uniform scaling is not an invariance: the features change.
  BodyPose a = pose_at(5), b = pose_at(6);
  for (auto* p : {&a, &b}) {
    for (auto& q : p->joint) q.x *= 3;
  }
  CHECK(motion_features(a, b).value[0] != doctest::Approx(slow.value[0]));
}

TEST_CASE("missing, NaN and degenerate joints give a status instead of features") {
  BodyPose a = pose_at(1), b = pose_at(2);
  b.tracked[0] = false;
  CHECK(motion_features(a, b).status == FeatureStatus::kMissingJoint);
  b = pose_at(2);
  b.joint[3].y = std::numeric_limits<double>::quiet_NaN();
  CHECK(motion_features(a, b).status == FeatureStatus::kMissingJoint);
  BodyPose zero;
  zero.tracked.fill(true);
  CHECK(motion_features(zero, zero).status == FeatureStatus::kDegenerateBody);

  // The stream measures motion over kLag frames: the first features come with frame kLag.
  static_assert(MotionFeatureStream::kLag == 3);
  MotionFeatureStream stream;
  for (int k = 0; k < 3; ++k) CHECK(stream.push(pose_at(k)).status == FeatureStatus::kNoPrevious);
  const MotionFeatures f3 = stream.push(pose_at(3));
  REQUIRE(f3.ok());
  CHECK(f3.value[0] == doctest::Approx(motion_features(pose_at(0), pose_at(3)).value[0]));
  BodyPose gone = pose_at(4);
  gone.tracked[4] = false;
  CHECK(stream.push(gone).status == FeatureStatus::kMissingJoint);
  // After a gap the motion is not measured across it: kLag new valid frames first.
  for (int k = 5; k < 8; ++k) CHECK(stream.push(pose_at(k)).status == FeatureStatus::kNoPrevious);
  CHECK(stream.push(pose_at(8)).ok());
}

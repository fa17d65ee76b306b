#include "algo/actions/features.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::actions {
namespace {

constexpr std::size_t idx(BodyJoint j) { return static_cast<std::size_t>(j); }


bool usable(const BodyPose& p) {
  for (std::size_t j = 0; j < kBodyJoints; ++j) {
    if (!p.tracked[j]) return false;
    const Point3& q = p.joint[j];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
  }
  return true;
}

// The angle between two directions, robust near 0 and pi (atan2 of |a x b| and a.b); 0 for a zero vector.
double rotation_angle(const Point3& a, const Point3& b) {
  const double c = dot(a, b);
  const double s = norm(cross(a, b));
  if (s == 0.0 && c == 0.0) return 0.0;
  return std::atan2(s, c);
}

// A body's scale below this many metres means a broken skeleton (a real forearm is about 0.25 m).
constexpr double kMinBodyScale = 1e-6;

}  // namespace

double body_scale(const BodyPose& pose) {
  if (!usable(pose)) return 0.0;
  const Point3& t = pose.joint[idx(BodyJoint::kTorso)];
  const double rf = norm(pose.joint[idx(BodyJoint::kRightHand)] - pose.joint[idx(BodyJoint::kRightElbow)]);
  const double lf = norm(pose.joint[idx(BodyJoint::kLeftHand)] - pose.joint[idx(BodyJoint::kLeftElbow)]);
  const double ru = norm(pose.joint[idx(BodyJoint::kRightElbow)] - t);
  const double lu = norm(pose.joint[idx(BodyJoint::kLeftElbow)] - t);
  return 0.25 * (rf + lf + ru + lu);
}

MotionFeatures motion_features(const BodyPose& previous, const BodyPose& current) {
  MotionFeatures f;
  if (!usable(previous) || !usable(current)) {
    f.status = FeatureStatus::kMissingJoint;
    return f;
  }
  // The scale of the two frames together: a uniform scaling multiplies both.
  const double scale = 0.5 * (body_scale(previous) + body_scale(current));
  if (!(scale > kMinBodyScale)) {
    f.status = FeatureStatus::kDegenerateBody;
    return f;
  }
  const Point3& t0 = previous.joint[idx(BodyJoint::kTorso)];
  const Point3& t1 = current.joint[idx(BodyJoint::kTorso)];
  struct Part {
    BodyJoint joint;
    BodyJoint bone_from;  // the bone whose rotation is the orientation feature: bone_from -> joint
  };
  constexpr Part kParts[4] = {{BodyJoint::kRightHand, BodyJoint::kRightElbow},
                              {BodyJoint::kLeftHand, BodyJoint::kLeftElbow},
                              {BodyJoint::kRightElbow, BodyJoint::kTorso},
                              {BodyJoint::kLeftElbow, BodyJoint::kTorso}};
  for (std::size_t k = 0; k < 4; ++k) {
    const Point3& p0 = previous.joint[idx(kParts[k].joint)];
    const Point3& p1 = current.joint[idx(kParts[k].joint)];
    // Relative to the torso: the motion of the part, not of the whole body.
    const Point3 d = (p1 - t1) - (p0 - t0);
    f.value[2 * k] = norm(d) / scale;
    const Point3 b0 = p0 - previous.joint[idx(kParts[k].bone_from)];
    const Point3 b1 = p1 - current.joint[idx(kParts[k].bone_from)];
    f.value[2 * k + 1] = rotation_angle(b0, b1);
  }
  f.value[8] = norm(t1 - t0) / scale;
  // Posture invariants of the current frame: how far each hand is from the torso, how bent each elbow is,
  // how far apart the hands are.
  const Point3& rh = current.joint[idx(BodyJoint::kRightHand)];
  const Point3& lh = current.joint[idx(BodyJoint::kLeftHand)];
  const Point3& re = current.joint[idx(BodyJoint::kRightElbow)];
  const Point3& le = current.joint[idx(BodyJoint::kLeftElbow)];
  const double s1 = body_scale(current);
  f.value[9] = norm(rh - t1) / s1;
  f.value[10] = norm(lh - t1) / s1;
  f.value[11] = rotation_angle(re - t1, rh - re);
  f.value[12] = rotation_angle(le - t1, lh - le);
  f.value[13] = norm(rh - lh) / s1;
  // Where each hand is relative to the other arm: the angle at the torso between the hand and the other
  // upper arm (a hand held in front of the body vs hanging at its side, a hand raised vs lowered).
  f.value[14] = rotation_angle(rh - t1, le - t1);
  f.value[15] = rotation_angle(lh - t1, re - t1);
  f.status = FeatureStatus::kOk;
  return f;
}

void PoseSmoother::configure(std::size_t frames) {
  frames_ = frames < 1 ? 1 : (frames > capacity::kMaxSmoothingFrames ? capacity::kMaxSmoothingFrames : frames);
  reset();
}

void PoseSmoother::reset() {
  valid_.fill(0);
  next_ = 0;
}

BodyPose PoseSmoother::push(const BodyPose& pose) {
  BodyPose out = pose;
  for (std::size_t j = 0; j < kBodyJoints; ++j) {
    const Point3& p = pose.joint[j];
    const bool ok = pose.tracked[j] && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    if (!ok) {
      valid_[j] = 0;
      continue;
    }
    ring_[j][next_] = p;
    if (valid_[j] < frames_) ++valid_[j];
    Point3 sum;
    for (std::size_t k = 0; k < valid_[j]; ++k) {
      const Point3& q = ring_[j][(next_ + frames_ - k) % frames_];
      sum.x += q.x;
      sum.y += q.y;
      sum.z += q.z;
    }
    const double n = static_cast<double>(valid_[j]);
    out.joint[j] = {sum.x / n, sum.y / n, sum.z / n};
  }
  next_ = (next_ + 1) % frames_;
  return out;
}

MotionFeatures MotionFeatureStream::push(const BodyPose& pose) {
  MotionFeatures f;
  if (!usable(pose)) {
    count_ = 0;
    f.status = FeatureStatus::kMissingJoint;
    return f;
  }
  // history_[next_] is the pose kLag frames ago once the ring is full.
  if (count_ == kLag) f = motion_features(history_[next_], pose);
  history_[next_] = pose;
  next_ = (next_ + 1) % kLag;
  if (count_ < kLag) ++count_;
  return f;
}

}  // namespace taskrec::actions

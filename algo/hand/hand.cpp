#include "algo/hand/hand.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::hand {

HandSample& record(History& history, std::uint64_t frame, const Skeleton& sk, bool skeleton_ok, HandNow& now) {
  const JointSample& rh = sk[Joint::kRightHand];
  now.ok = skeleton_ok && sk.tracked && rh.seen();
  if (now.ok) now.p = rh.position();
  HandSample& h = history.put(frame);
  h.ok = now.ok;
  h.p = now.p;
  const JointSample& re = sk[Joint::kRightElbow];
  const Vec3 fa{rh.x - re.x, rh.y - re.y, rh.z - re.z};
  const float len = std::sqrt(fa.x * fa.x + fa.y * fa.y + fa.z * fa.z);
  h.u_ok = now.ok && re.seen() && len > 0.05f && std::isfinite(len);
  h.u = h.u_ok ? Vec3{fa.x / len, fa.y / len, fa.z / len} : Vec3{0, 0, 0};
  const JointSample& torso = sk[Joint::kTorso];
  h.object_ok = false;
  h.torso_ok = now.ok && torso.seen();
  h.torso = torso.position();
  return h;
}

bool RestDetector::update(const History& history, std::uint64_t frame, const HandNow& now) {
  bool still = now.ok;
  if (still) frames_ = frames_ < kRestFrames ? frames_ + 1 : frames_;
  for (std::uint32_t k = 1; still && k < frames_; ++k) {
    const HandSample* before = history.at(frame - k);
    still = before && before->ok && distance(before->p, now.p) < kStillRadius;
  }
  if (!still) frames_ = now.ok ? 1 : 0;
  return still;
}

bool farthest_stretch(const History& history, std::uint64_t from, std::uint64_t to, std::uint64_t& at) {
  if (to >= from + kHistoryFrames) from = to - kHistoryFrames + 1;
  float farthest = -1;
  for (std::uint64_t f = from; f <= to; ++f) {
    const HandSample* h = history.at(f);
    if (!h || !h->ok || !h->torso_ok) continue;
    const float d = distance(h->p, h->torso);
    if (d > farthest) {
      farthest = d;
      at = f;
    }
  }
  return farthest >= 0;
}

float reach_cost(Vec3 p, Vec3 a, Vec3 u, float length) {
  const Vec3 d = p - a;
  const float t = std::clamp(dot(d, u), 0.0f, length);
  return scene::segment_distance(p, a, u, length) + 0.5f * t;
}

long reached_object(const History& history, const scene::Scene& scene, std::uint64_t from, std::uint64_t to,
                    float radius, float reach_m, std::uint64_t& at) {
  if (!farthest_stretch(history, from, to, at)) return -1;
  const std::uint64_t f0 = at > from + 6 ? at - 6 : from, f1 = std::min(at + 15, to);
  long best_n = -1;
  float best = radius;
  for (std::uint64_t f = f0; f <= f1; ++f) {
    const HandSample* h = history.at(f);
    if (!h || !h->ok) continue;
    for (std::size_t n = 0; n < scene.size(); ++n) {
      if (scene[n].shape.empty()) continue;
      // A hand takes an object from above: its top is what the hand comes to.
      const float d = reach_cost(scene[n].object.top, h->p, h->u, h->u_ok ? reach_m : 0.0f);
      if (d < best) {
        best = d;
        best_n = static_cast<long>(n);
        at = f;
      }
    }
  }
  return best_n;
}

void HeldObject::hold(const scene::ObjectRow& corrected) {
  row_ = corrected;
  if (state_ == State::kFree) state_ = State::kHeld;
}

bool HeldObject::rest(bool full, const scene::ObjectRow& followed) {
  if (!full || (state_ != State::kFree && state_ != State::kHeld)) return false;
  // Followed by the tracker but not yet held by label (its take was not accepted): it holds that object.
  if (state_ == State::kFree) row_ = followed;
  state_ = State::kRestAsked;
  return true;
}

void HeldObject::moved() {
  if (state_ == State::kRestChecked) state_ = State::kHeld;
}

bool HeldObject::segmentation_started() {
  if (state_ != State::kRestAsked) return false;
  state_ = State::kRestChecking;
  return true;
}

void HeldObject::answered(bool found, Vec3 at) {
  if (state_ != State::kRestChecking) return;
  state_ = found ? State::kPutDownSeen : State::kRestChecked;
  if (found) put_down_ = at;
}

bool HeldObject::take_put_down(Vec3& at) {
  if (state_ != State::kPutDownSeen) return false;
  state_ = State::kRestChecked;
  at = put_down_;
  return true;
}

}  // namespace taskrec::hand

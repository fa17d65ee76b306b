#include "hal/fake/choreography.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::hal::sim {

std::uint32_t default_gesture_frames(Gesture g) {
  switch (g) {
    case Gesture::kRest: return 30;
    case Gesture::kTake: return 45;
    case Gesture::kRelease: return 40;
    case Gesture::kCut: return 60;
    case Gesture::kPour: return 60;
    case Gesture::kPoint: return 30;
    case Gesture::kStop: return 30;
    case Gesture::kStart: return 36;
  }
  return 30;
}

namespace {

constexpr float kPi = 3.14159265f;

// Minimum-jerk progress through [0, 1].
float ease(float s) {
  s = s < 0 ? 0 : (s > 1 ? 1 : s);
  return s * s * s * (10 + s * (-15 + 6 * s));
}
// The part of [a, b] that s has covered, eased.
float span(float s, float a, float b) { return ease((s - a) / (b - a)); }
Vec3 lerp(Vec3 a, Vec3 b, float u) { return a + (b - a) * u; }
// `to` moved away from (amplitude > 1) or towards `from`; exactly `to` at amplitude 1 (the default person).
Vec3 scaled_from(Vec3 from, Vec3 to, float amplitude) { return amplitude == 1.0f ? to : from + (to - from) * amplitude; }

// The elbow of a two-link arm, bending towards `pole`; `hand` is pulled in when out of reach.
void solve_arm(Vec3 shoulder, Vec3& hand, Vec3 pole, float l1, float l2, Vec3& elbow) {
  Vec3 to = hand - shoulder;
  float d = norm(to);
  const float reach = l1 + l2 - 1e-3f;
  const Vec3 u = normalized(to);
  if (d > reach) {
    hand = shoulder + u * reach;
    d = reach;
  }
  if (d < 0.05f) d = 0.05f;
  const float a = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
  const float h = std::sqrt(std::fmax(0.0f, l1 * l1 - a * a));
  const Vec3 w = normalized(pole - u * dot(pole, u));
  elbow = shoulder + u * a + w * h;
}

}  // namespace

float Choreography::lean_towards(Vec3 shoulder, Vec3 target) const {
  // The horizontal shift L along dir with |target - (shoulder + L dir)| = reach: the smaller root of
  // L^2 - 2 L (v.dir) + |v|^2 - reach^2 = 0.
  constexpr float kMaxLean = 0.40f;  // a person bends this far over a counter
  const float reach = body_.upper_arm + body_.forearm - 2e-3f;
  const Vec3 v = target - shoulder;
  if (norm(v) <= reach) return 0;
  const Vec3 dir = normalized(Vec3{v.x, v.y, 0});
  const float b = dot(v, dir);
  const float disc = b * b - dot(v, v) + reach * reach;
  const float lean = disc >= 0 ? b - std::sqrt(disc) : b;
  return std::clamp(lean, 0.0f, kMaxLean);
}

Vec3 Choreography::grasp_point(int object) const {
  const auto& spec = kObjects[static_cast<std::size_t>(object)];
  const Vec3 c = home_[static_cast<std::size_t>(object)];
  return c + Vec3{0, 0, spec.half.z + body_.hand_radius * 0.6f};
}

void Choreography::init(const Scenario& scenario, const KitchenLayout& layout, const BodySpec& body) {
  scenario_ = &scenario;
  layout_ = layout;
  body_ = body;
  for (std::size_t k = 0; k < kKitchenObjects; ++k) {
    home_[k] = sim::object_home(k, layout);
  }
  const float y = layout.person_y - 0.10f;
  right_rest_ = {-body.shoulder_half_width - 0.05f, y, body.hip_z + 0.02f};
  left_rest_ = {body.shoulder_half_width + 0.05f, y, body.hip_z + 0.02f};
  hold_ = {-0.12f, layout.person_y - 0.32f, layout.table_top_z + 0.26f};
  // Walk the script once to know where each segment starts and what the hands hold.
  std::uint64_t t = 0;
  Vec3 r = right_rest_, l = left_rest_;
  int held = -1, last_action = -1, last_object = -1;
  for (std::size_t k = 0; k < scenario.steps; ++k) {
    const ScriptStep& step = scenario.script[k];
    Segment& seg = seg_[k];
    seg.start = t;
    seg.right_from = r;
    seg.left_from = l;
    seg.held_at_start = held;
    seg.last_action = last_action;
    seg.last_object = last_object;
    float tilt = 0;
    Vec3 rn = right_hand(seg, step, 1.0f, tilt);
    l = left_hand(seg, step, 1.0f);
    r = rn;
    switch (step.gesture) {
      case Gesture::kTake: held = step.object; break;
      case Gesture::kRelease: held = -1; break;
      default: break;
    }
    if (step.gesture == Gesture::kTake || step.gesture == Gesture::kRelease || step.gesture == Gesture::kCut ||
        step.gesture == Gesture::kPour) {
      last_action = static_cast<int>(step.gesture);
      last_object = step.object;
    }
    t += step.frames;
  }
  total_ = t;
}

Vec3 Choreography::right_hand(const Segment& seg, const ScriptStep& step, float s, float& tilt) const {
  tilt = 0;
  const Vec3 from = seg.right_from;
  switch (step.gesture) {
    case Gesture::kTake: {
      const Vec3 g = grasp_point(step.object), above = g + Vec3{0, 0, 0.08f};
      if (s < 0.45f) return lerp(from, above, span(s, 0, 0.45f));
      if (s < 0.6f) return lerp(above, g, span(s, 0.45f, 0.6f));
      return lerp(g, hold_, span(s, 0.6f, 1.0f));
    }
    case Gesture::kRelease: {
      const Vec3 g = grasp_point(step.object), above = g + Vec3{0, 0, 0.08f};
      if (s < 0.35f) return lerp(from, above, span(s, 0, 0.35f));
      if (s < 0.6f) return lerp(above, g, span(s, 0.35f, 0.6f));
      return lerp(g, right_rest_, span(s, 0.6f, 1.0f));
    }
    case Gesture::kPour: {
      const Vec3 cup = home_[4];  // over the cup, where the pour goes
      const Vec3 spout = cup + Vec3{-0.12f, 0.0f, 0.30f};
      if (s < 0.3f) return lerp(from, spout, span(s, 0, 0.3f));
      if (s < 0.8f) {
        tilt = (s < 0.55f ? span(s, 0.3f, 0.55f) : 1.0f - span(s, 0.55f, 0.8f)) * 1.7f;  // up to ~100 degrees
        return spout;
      }
      return lerp(spout, hold_, span(s, 0.8f, 1.0f));
    }
    case Gesture::kCut: {
      const Vec3 board = home_[0] + Vec3{0, 0, 0.12f};
      if (s < 0.25f) return lerp(from, board, span(s, 0, 0.25f));
      if (s < 0.85f) {
        const float phase = (s - 0.25f) / 0.6f;  // three strokes
        return board - Vec3{0, 0, 0.06f * body_.gesture_amplitude * 0.5f * (1.0f - std::cos(phase * 3 * 2 * kPi))};
      }
      return lerp(board, hold_, span(s, 0.85f, 1.0f));
    }
    default:
      return from;  // the left arm's gestures and rest keep the right hand where it is
  }
}

Vec3 Choreography::left_hand(const Segment& seg, const ScriptStep& step, float s) const {
  const Vec3 from = seg.left_from;
  const float py = layout_.person_y;
  switch (step.gesture) {
    case Gesture::kPoint: {
      const Vec3 at = scaled_from(left_rest_, {0.22f, py - 0.52f, body_.shoulder_z - 0.12f}, body_.gesture_amplitude);
      return s < 0.4f ? lerp(from, at, span(s, 0, 0.4f)) : lerp(at, left_rest_, span(s, 0.6f, 1.0f));
    }
    case Gesture::kStop: {
      const Vec3 palm = scaled_from(left_rest_, {body_.shoulder_half_width + 0.06f, py - 0.38f, body_.shoulder_z + 0.08f},
                                    body_.gesture_amplitude);
      return s < 0.35f ? lerp(from, palm, span(s, 0, 0.35f)) : lerp(palm, left_rest_, span(s, 0.7f, 1.0f));
    }
    case Gesture::kStart: {
      const Vec3 up{body_.shoulder_half_width + 0.10f, py - 0.25f, body_.shoulder_z + 0.05f};
      if (s < 0.25f) return lerp(from, up, span(s, 0, 0.25f));
      if (s < 0.75f) return up + Vec3{0.08f * body_.gesture_amplitude * std::sin((s - 0.25f) / 0.5f * 2 * 2 * kPi), 0, 0};
      return lerp(up, left_rest_, span(s, 0.75f, 1.0f));
    }
    default:
      return from;
  }
}

void Choreography::at(std::uint64_t frame, Pose& p, GroundTruth& truth) const {
  const Scenario& sc = *scenario_;
  // The segment holding this frame (the last one past the end).
  std::size_t k = 0;
  while (k + 1 < sc.steps && seg_[k + 1].start <= frame) ++k;
  const Segment& seg = seg_[k];
  const ScriptStep& step = sc.script[k];
  const std::uint64_t local = frame - seg.start;
  const bool past_end = frame >= total_;
  const float s = past_end ? 1.0f : (static_cast<float>(local) + 1.0f) / static_cast<float>(step.frames);
  float tilt = 0;
  Vec3 rh = right_hand(seg, step, s, tilt);
  Vec3 lh = left_hand(seg, step, s);

  // Breathing: the upper body sways by a centimetre at 0.25 Hz (rest is not perfectly still).
  const float sway = 0.01f * std::sin(static_cast<float>(frame) * (2 * kPi * 0.25f / 30.0f));
  const float py = layout_.person_y;
  p.hip = {0, py, body_.hip_z};
  p.neck = {sway, py, body_.shoulder_z + 0.02f};
  p.head = {sway, py, body_.shoulder_z + 0.17f};
  p.torso = {sway * 0.5f, py, 0.5f * (body_.hip_z + body_.shoulder_z)};
  p.right_shoulder = {-body_.shoulder_half_width + sway, py, body_.shoulder_z};
  p.left_shoulder = {body_.shoulder_half_width + sway, py, body_.shoulder_z};
  // Out of the right arm's reach, the person leans over the table: the upper body moves horizontally
  // towards the hand's target until the arm reaches it (at most kMaxLean), the torso joint by half.
  const float lean = lean_towards(p.right_shoulder, rh);
  if (lean > 0) {
    const Vec3 dir = normalized(Vec3{rh.x - p.right_shoulder.x, rh.y - p.right_shoulder.y, 0});
    const Vec3 shift = dir * lean;
    p.neck = p.neck + shift;
    p.head = p.head + shift;
    p.right_shoulder = p.right_shoulder + shift;
    p.left_shoulder = p.left_shoulder + shift;
    p.torso = p.torso + shift * 0.5f;
  }
  solve_arm(p.right_shoulder, rh, {-0.6f, 0.3f, -1.0f}, body_.upper_arm, body_.forearm, p.right_elbow);
  solve_arm(p.left_shoulder, lh, {0.6f, 0.3f, -1.0f}, body_.upper_arm, body_.forearm, p.left_elbow);
  p.right_hand = rh;
  p.left_hand = lh;

  // Objects at home, except the one in the hand.
  int held = seg.held_at_start;
  if (!past_end) {
    if (step.gesture == Gesture::kTake && s >= 0.6f) held = step.object;
    if (step.gesture == Gesture::kRelease && s >= 0.6f) held = -1;
  } else if (step.gesture == Gesture::kTake) {
    held = step.object;
  } else if (step.gesture == Gesture::kRelease) {
    held = -1;
  }
  for (std::size_t o = 0; o < kKitchenObjects; ++o) {
    p.object_centre[o] = home_[o];
    p.object_axes[o] = Frame3{};
  }
  p.held = held;
  if (held >= 0) {
    const auto h = static_cast<std::size_t>(held);
    const Vec3 offset = home_[h] - grasp_point(held);  // the grip, as taken
    const Frame3 r = rotation_yz(-tilt, 0);
    p.object_axes[h] = r;
    p.object_centre[h] = rh + r.to_world(offset);
  }

  truth.frame = frame;
  truth.gesture = past_end ? Gesture::kRest : step.gesture;
  truth.gesture_object = past_end ? -1 : step.object;
  truth.in_hand = held;
  const bool subtask = step.gesture == Gesture::kTake || step.gesture == Gesture::kRelease ||
                       step.gesture == Gesture::kCut || step.gesture == Gesture::kPour;
  truth.subtask_action = subtask ? static_cast<int>(step.gesture) : seg.last_action;
  truth.subtask_object = subtask ? step.object : seg.last_object;
  if (past_end && !subtask) {
    truth.subtask_action = seg.last_action;
    truth.subtask_object = seg.last_object;
  }
  truth.slice_end = subtask && !past_end && local + 1 == step.frames;
}

}  // namespace taskrec::hal::sim

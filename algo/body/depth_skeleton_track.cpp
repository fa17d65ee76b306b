// The depth skeleton's tracking of a frame (DepthSkeleton::track): the geodesic extrema, the hands found
// among them, assigned to the sides and smoothed; the elbows on the hands' paths. The graph, the person and
// the geodesic distances are depth_skeleton.cpp's.
#include <algorithm>
#include <cmath>
#include <limits>

#include "algo/body/depth_skeleton.hpp"
#include "algo/body/depth_skeleton_internal.hpp"

namespace taskrec::body {

using detail::dist2;
using detail::kInf;
using detail::kMinValidShare;

void DepthSkeleton::find_extrema(std::uint32_t torso_node) {
  for (std::size_t k = 0; k < person_count_; ++k) {
    geo_torso_[queue_[k]] = kInf;
    pred_[queue_[k]] = -1;
  }
  dijkstra(torso_node, geo_torso_.data(), pred_.data());
  for (std::size_t k = 0; k < person_count_; ++k) geo_multi_[queue_[k]] = geo_torso_[queue_[k]];
  extremum_count_ = 0;
  // An extremum must stand out of what the sources already cover by more than two edges.
  const float min_gain = 2.0f * config_.max_edge_m;
  for (std::size_t e = 0; e < config_.extrema; ++e) {
    std::uint32_t best = torso_node;
    float bd = -1;
    for (std::size_t k = 0; k < person_count_; ++k) {
      const std::uint32_t n = queue_[k];
      if (geo_multi_[n] > bd && geo_multi_[n] < kInf) bd = geo_multi_[n], best = n;
    }
    if (bd < min_gain) break;
    Extremum& x = extrema_[extremum_count_];
    const float* p = &xyz_[3 * best];
    x.x = p[0], x.y = p[1], x.z = p[2];
    project(p[0], p[1], p[2], x.u, x.v);
    x.geodesic_m = geo_torso_[best];
    x.role = Extremum::kOther;
    extremum_node_[extremum_count_++] = best;
    dijkstra(best, geo_multi_.data(), nullptr);
  }
}

// The mean of the nodes near `node`: the hand's end (`inside` false: the nodes within the window that are
// geodesically nearer the torso, a tip's hand) or its middle (`inside` true: the window's nodes on either side
// along the path, the chain's hand).
void DepthSkeleton::hand_centre(std::uint32_t node, Vec3& out, bool inside) const {
  const float* e = &xyz_[3 * node];
  const float w2 = config_.hand_window_m * config_.hand_window_m;
  const float g1 = geo_torso_[node] + (inside ? config_.hand_window_m : 0.0f);
  const float g = geo_torso_[node] - (inside ? config_.hand_window_m : 2.0f * config_.hand_window_m);
  double sx = 0, sy = 0, sz = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < person_count_; ++k) {
    const std::uint32_t m = queue_[k];
    if (geo_torso_[m] < g || geo_torso_[m] > g1) continue;
    const float* p = &xyz_[3 * m];
    if (dist2(p, e) > w2) continue;
    sx += p[0], sy += p[1], sz += p[2];
    ++n;
  }
  const double inv = 1.0 / static_cast<double>(n);  // n >= 1: the extremum itself
  out[0] = static_cast<float>(sx * inv), out[1] = static_cast<float>(sy * inv), out[2] = static_cast<float>(sz * inv);
}

// Every person node's root class: where its path to the torso comes within root_geodesic_m of it, that node
// relative to the torso: beside it (image left or right), above (the head) or below (the lower body). Each
// node is walked once: a path is followed up to a node already classified or to its root.
void DepthSkeleton::classify_roots(const Vec3& torso) {
  for (std::size_t k = 0; k < person_count_; ++k) root_class_[queue_[k]] = kRootUnknown;
  for (std::size_t k = 0; k < person_count_; ++k) {
    std::size_t len = 0;
    std::int32_t n = static_cast<std::int32_t>(queue_[k]);
    std::uint8_t c = kRootUnknown;
    while (n >= 0) {
      const auto u = static_cast<std::uint32_t>(n);
      if (root_class_[u] != kRootUnknown) {
        c = root_class_[u];
        break;
      }
      path_[len++] = u;
      if (geo_torso_[u] <= config_.root_geodesic_m || pred_[u] < 0) {
        const float dx = xyz_[3 * u] - torso[0], dy = xyz_[3 * u + 1] - torso[1];
        c = std::fabs(dx) >= std::fabs(dy) ? (dx < 0 ? kRootImageLeft : kRootImageRight)
                                           : (dy < 0 ? kRootAbove : kRootBelow);
        break;
      }
      n = pred_[u];
    }
    for (std::size_t q = 0; q < len; ++q) root_class_[path_[q]] = c;
  }
}

std::uint32_t DepthSkeleton::root_of(std::uint32_t node) const {
  std::int32_t n = static_cast<std::int32_t>(node);
  while (pred_[static_cast<std::size_t>(n)] >= 0 && geo_torso_[static_cast<std::size_t>(n)] > config_.root_geodesic_m) {
    n = pred_[static_cast<std::size_t>(n)];
  }
  return static_cast<std::uint32_t>(n);
}

// The arm chain on the path from `tip` to the torso (see object_slack_m): true, with the chain's hand and
// elbow nodes, when the tip lies more than object_slack_m beyond the chain's hand.
bool DepthSkeleton::arm_chain(std::uint32_t tip, std::uint32_t& hand, std::uint32_t& elbow) {
  if (config_.object_slack_m <= 0) return false;
  std::size_t len = 0;
  for (std::int32_t n = static_cast<std::int32_t>(tip); n >= 0 && len < nodes_; n = pred_[static_cast<std::size_t>(n)]) {
    path_[len++] = static_cast<std::uint32_t>(n);
  }
  // From the torso end outwards: path_[len - 1] is the torso node.
  std::size_t k = len;
  while (k > 0 && geo_torso_[path_[k - 1]] < config_.shoulder_geodesic_m) --k;
  if (k == 0) return false;
  const float* shoulder = &xyz_[3 * path_[k - 1]];
  const float u2 = config_.upper_arm_m * config_.upper_arm_m, f2 = config_.forearm_m * config_.forearm_m;
  while (k > 0 && dist2(&xyz_[3 * path_[k - 1]], shoulder) < u2) --k;
  if (k == 0) return false;
  elbow = path_[k - 1];
  const float* e = &xyz_[3 * elbow];
  while (k > 0 && dist2(&xyz_[3 * path_[k - 1]], e) < f2) --k;
  if (k == 0) return false;
  hand = path_[k - 1];
  return geo_torso_[tip] - geo_torso_[hand] > config_.object_slack_m;
}

namespace {

void smooth(JointEstimate& out, const JointEstimate& prev, bool have_prev, const Vec3& m, float a, float jump) {
  const float dx = m[0] - prev.x, dy = m[1] - prev.y, dz = m[2] - prev.z;
  if (have_prev && dx * dx + dy * dy + dz * dz < jump * jump) {
    out.x = prev.x + a * dx, out.y = prev.y + a * dy, out.z = prev.z + a * dz;
  } else {
    out.x = m[0], out.y = m[1], out.z = m[2];
  }
}

float distance_to(const Vec3& m, const JointEstimate& j) {
  const float dx = m[0] - j.x, dy = m[1] - j.y, dz = m[2] - j.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

// The geodesic extremum whose hand is nearest `predicted` (see track_gate_m), other than the other hand's
// (`other_tip`, or within kOtherHandM of `other_hand`, which may be null) and the head: true with its hand,
// elbow and node when it is within track_gate_m of the prediction.
bool DepthSkeleton::track_hand(std::size_t /*side*/, const Vec3& predicted, const Vec3* other_hand,
                               std::uint32_t other_tip, Vec3& hand, Vec3& elbow, float& elbow_conf,
                               std::uint32_t& tip) const {
  constexpr float kOtherHandM = 0.08f;
  float best = config_.track_gate_m;
  bool found = false;
  for (std::size_t k = 0; k < extremum_count_; ++k) {
    const Extremum& x = extrema_[k];
    const std::uint32_t node = extremum_node_[k];
    if (x.role == Extremum::kHead || x.geodesic_m < config_.min_hand_geodesic_m || node == other_tip) continue;
    Vec3 c, e;
    hand_centre(node, c, false);
    const float conf = elbow_on_path(node, c, e);
    behind(c, config_.hand_depth_m);
    if (other_hand != nullptr && dist2(c, *other_hand) < kOtherHandM * kOtherHandM) continue;
    const float d = std::sqrt(dist2(c, predicted));
    if (d >= best) continue;
    best = d;
    found = true;
    behind(e, config_.elbow_depth_m);
    for (int a = 0; a < 3; ++a) hand[a] = c[a], elbow[a] = e[a];
    elbow_conf = conf;
    tip = node;
  }
  return found;
}

void DepthSkeleton::assign_and_smooth(const Vec3 hand_in[2], const float root_x[2], const bool found[2],
                                      const Vec3 elbow_in[2], const float elbow_conf_in[2],
                                      const std::uint32_t tip_in[2], const bool trackable_in[2],
                                      const bool across_in[2], const Vec3& torso,
                                      Skeleton& out) {
  const auto& hand = hand_in;
  // slot[k]: which measurement (0, 1) goes to side k (0 right, 1 left); -1 none.
  int slot[2] = {-1, -1};
  const bool known[2] = {have_previous_ && unseen_[0] < kHandMemoryFrames,
                         have_previous_ && unseen_[1] < kHandMemoryFrames};
  const int measured = static_cast<int>(found[0]) + static_cast<int>(found[1]);
  // The person faces the camera: their right hand is on the image's left (smaller x) unless mirrored.
  // The roots (near the shoulders) tell the sides even when a hand reaches across the body: the person
  // faces the camera, so their right arm is on the image's left (smaller x) unless the image is mirrored.
  // Roots nearer each other (or the torso's midline) than kSideMargin leave it to the previous frame.
  constexpr float kSideMargin = 0.06f;
  const float sign = config_.mirrored ? -1.0f : 1.0f;
  if (measured == 2) {
    const float split = sign * (root_x[1] - root_x[0]);  // > 0: the first is the right hand
    if (std::fabs(split) < kSideMargin && known[0] && known[1]) {
      const float keep = distance_to(hand[0], previous_.joints[kRightHand]) + distance_to(hand[1], previous_.joints[kLeftHand]);
      const float swap = distance_to(hand[1], previous_.joints[kRightHand]) + distance_to(hand[0], previous_.joints[kLeftHand]);
      slot[0] = keep <= swap ? 0 : 1;
    } else {
      slot[0] = split >= 0 ? 0 : 1;
    }
    slot[1] = 1 - slot[0];
  } else if (measured == 1) {
    const Vec3& m = hand[0];
    const float side_x = sign * (root_x[0] - torso[0]);  // < 0: the right side
    int side;
    if (std::fabs(side_x) >= kSideMargin || !(known[0] || known[1])) {
      side = side_x < 0 ? 0 : 1;
    } else if (known[0] && known[1]) {
      side = distance_to(m, previous_.joints[kRightHand]) <= distance_to(m, previous_.joints[kLeftHand]) ? 0 : 1;
    } else {
      const int k = known[0] ? 0 : 1;
      const JointEstimate& pj = previous_.joints[k == 0 ? kRightHand : kLeftHand];
      side = distance_to(m, pj) < config_.max_jump_m ? k : 1 - k;
    }
    slot[side] = 0;
  }
  // Each side's measurement, then the tracking: a hand measured more than twice track_gate_m from its
  // prediction (or not at all) takes the extremum nearest the prediction when one is within track_gate_m.
  // Hands placed on an object's path (the reach, the arm chain) are left as they are.
  Vec3 mh[2] = {}, me[2] = {};
  float mc[2] = {0, 0};
  std::uint32_t mt[2] = {0, 0};
  bool have[2] = {false, false}, trackable[2] = {false, false}, across[2] = {false, false};
  for (int side = 0; side < 2; ++side) {
    if (slot[side] < 0) continue;
    trackable[side] = trackable_in[slot[side]];
    across[side] = across_in[slot[side]];
    const auto m = static_cast<std::size_t>(slot[side]);
    for (int a = 0; a < 3; ++a) mh[side][a] = hand[m][a], me[side][a] = elbow_in[m][a];
    mc[side] = elbow_conf_in[m];
    mt[side] = tip_in[m];
    have[side] = true;
  }
  if (config_.track_gate_m > 0) {
    for (int side = 0; side < 2; ++side) {
      const auto s = static_cast<std::size_t>(side);
      if (!known[s] || unseen_[s] != 0 || (have[side] && !trackable[side])) continue;
      const JointEstimate& pj = previous_.joints[side == 0 ? kRightHand : kLeftHand];
      const Vec3 predicted{pj.x + velocity_[s][0], pj.y + velocity_[s][1], pj.z + velocity_[s][2]};
      const float dev = have[side] ? std::sqrt(dist2(mh[side], predicted)) : kInf;
      if (dev <= 2.0f * config_.track_gate_m) continue;
      const int o = 1 - side;
      Vec3 h, e;
      float c = 0;
      std::uint32_t t = 0;
      if (track_hand(s, predicted, have[o] ? &mh[o] : nullptr, have[o] ? mt[o] : 0xffffffffu, h, e, c, t)) {
        for (int a = 0; a < 3; ++a) mh[side][a] = h[a], me[side][a] = e[a];
        mc[side] = c;
        mt[side] = t;
        have[side] = true;
      }
    }
  }
  // The other hand reaching across the body (its forearm in front of the trunk, see across_front_m) hides
  // this one, which rests behind the forearm: a measurement farther than track_gate_m from its last estimate
  // is the elbow or the shoulder beside it; the last estimate stays, with confidence 0.5, for at most
  // kHiddenFrames frames.
  bool hidden[2] = {false, false};
  for (int side = 0; side < 2; ++side) {
    const auto s = static_cast<std::size_t>(side);
    if (!across[1 - side] || across[side] || !known[s] || unseen_[s] != 0 || hidden_[s] >= kHiddenFrames) {
      if (!across[1 - side]) hidden_[s] = 0;
      continue;
    }
    const JointEstimate& pj = previous_.joints[side == 0 ? kRightHand : kLeftHand];
    const JointEstimate& pe = previous_.joints[side == 0 ? kRightElbow : kLeftElbow];
    const Vec3 last{pj.x, pj.y, pj.z};
    if (have[side] && std::sqrt(dist2(mh[side], last)) <= config_.track_gate_m) continue;
    mh[side][0] = pj.x, mh[side][1] = pj.y, mh[side][2] = pj.z;
    me[side][0] = pe.x, me[side][1] = pe.y, me[side][2] = pe.z;
    mc[side] = pe.confidence;
    have[side] = true;
    hidden[side] = true;
    ++hidden_[s];
  }
  const float a = config_.smoothing, jump = config_.max_jump_m;
  for (int side = 0; side < 2; ++side) {
    const std::size_t hj = side == 0 ? kRightHand : kLeftHand, ej = side == 0 ? kRightElbow : kLeftElbow;
    const auto s = static_cast<std::size_t>(side);
    if (!have[side]) {
      // Not seen: the last position stays (for the assignment and for callers that hold joints), untrusted.
      out.joints[hj] = previous_.joints[hj];
      out.joints[ej] = previous_.joints[ej];
      out.joints[hj].confidence = 0;
      out.joints[ej].confidence = 0;
      velocity_[s] = {0, 0, 0};
      if (unseen_[s] < kHandMemoryFrames) ++unseen_[s];
      continue;
    }
    const bool recent = known[s] && unseen_[s] == 0;
    smooth(out.joints[hj], previous_.joints[hj], recent, mh[side], a, jump);
    smooth(out.joints[ej], previous_.joints[ej], recent && previous_.joints[ej].confidence > 0, me[side], a, jump);
    const JointEstimate& pj = previous_.joints[hj];
    if (recent) {
      velocity_[s] = {out.joints[hj].x - pj.x, out.joints[hj].y - pj.y, out.joints[hj].z - pj.z};
    } else {
      velocity_[s] = {0, 0, 0};
    }
    out.joints[hj].confidence = hidden[side] ? 0.5f : 1.0f;
    out.joints[ej].confidence = mc[side];
    if (hidden[side]) velocity_[s] = {0, 0, 0};
    unseen_[s] = 0;
  }
  smooth(out.joints[kTorso], previous_.joints[kTorso], have_previous_ && previous_.tracked, torso, a, jump);
  out.joints[kTorso].confidence = 1.0f;
  out.tracked = true;
  previous_ = out;
  have_previous_ = true;
}

BodyStatus DepthSkeleton::track(const std::uint16_t* depth_mm, std::size_t width, std::size_t height, Skeleton& out) {
  out = Skeleton{};
  counts_ = TrackCounts{};
  extremum_count_ = 0;
  person_label_ = 0;
  if (!configured_ || depth_mm == nullptr || width != width_ || height != height_) return BodyStatus::kInvalidArgument;
  build_nodes(depth_mm);
  const float margin = config_.background_margin_m;
  const bool bg = background_frames_ > 0;
  for (std::size_t n = 0; n < nodes_; ++n) {
    const float z = xyz_[3 * n + 2];
    const bool valid = z > 0;
    counts_.valid_nodes += valid;
    const float b = background_z_[n];
    foreground_[n] = valid && (!bg || b == 0 || z < b - margin);
    counts_.foreground_nodes += foreground_[n];
  }
  if (static_cast<float>(counts_.valid_nodes) < kMinValidShare * static_cast<float>(nodes_)) {
    if (previous_.tracked) previous_.tracked = false;
    return BodyStatus::kNoDepth;
  }
  if (!find_person()) {
    previous_.tracked = false;
    return BodyStatus::kNoPerson;
  }
  Vec3 torso;
  find_torso(torso);
  const std::uint32_t torso_node = nearest_node(torso);
  find_extrema(torso_node);
  counts_.extrema = extremum_count_;

  // The head: an extremum above the torso (within 45 degrees of the image's up), near it geodesically; the
  // one nearest the torso's vertical.
  int head = -1;
  float head_dx = kInf;
  for (std::size_t k = 0; k < extremum_count_; ++k) {
    const Extremum& x = extrema_[k];
    const float dx = std::fabs(x.x - torso[0]), dy = x.y - torso[1];
    if (dy < -0.15f && dx < -dy && x.geodesic_m <= config_.head_max_geodesic_m && dx < head_dx) {
      head = static_cast<int>(k), head_dx = dx;
    }
  }
  if (head >= 0) extrema_[static_cast<std::size_t>(head)].role = Extremum::kHead;
  counts_.head = head >= 0;
  // Hand candidates: the other extrema far enough from the torso whose root is not the lower body's (where
  // a body cut by the table or by the image's bottom edge ends); the two farthest are the hands.
  int hands[2] = {-1, -1};
  // An extremum rooted below the torso near the midline but in front of the trunk's surface by more than
  // across_front_m is a forearm lying across the body (its hand reaching to the other side), not the lower
  // body; the largest such is the candidate for a side that has none (`front`).
  const float kFrontM = config_.across_front_m;
  int front = -1;
  for (std::size_t k = 0; k < extremum_count_; ++k) {
    Extremum& x = extrema_[k];
    const float* r = &xyz_[3 * root_of(extremum_node_[k])];
    x.root_dx = r[0] - torso[0], x.root_dy = r[1] - torso[1];
    if (static_cast<int>(k) == head || x.geodesic_m < config_.min_hand_geodesic_m) continue;
    if (x.root_dy > 0.05f && std::fabs(x.root_dx) < 0.10f) {  // the lower body, or a forearm across the body
      if (x.z < torso[2] - kFrontM && (front < 0 || x.geodesic_m > extrema_[static_cast<std::size_t>(front)].geodesic_m)) {
        front = static_cast<int>(k);
      }
      continue;
    }
    x.role = Extremum::kHandCandidate;
    ++counts_.hand_candidates;
    const int kk = static_cast<int>(k);
    if (hands[0] < 0 || x.geodesic_m > extrema_[static_cast<std::size_t>(hands[0])].geodesic_m) {
      hands[1] = hands[0], hands[0] = kk;
    } else if (hands[1] < 0 || x.geodesic_m > extrema_[static_cast<std::size_t>(hands[1])].geodesic_m) {
      hands[1] = kk;
    }
  }
  // Two candidates on one side (a hand reaching across the body merges with the other arm's extremum, and
  // the second candidate is a shoulder) or one only: the missing side's hand is the node farthest from the
  // torso among those whose path passes that side's shoulder.
  std::uint32_t tips[2] = {0, 0};
  // A hand the tracking may replace (see track_gate_m): a plain extremum or the fallback below, not a hand
  // placed on an object's path by the reach or the arm chain.
  bool trackable[2] = {false, false};
  for (int h = 0; h < 2; ++h) {
    if (hands[h] >= 0) tips[h] = extremum_node_[static_cast<std::size_t>(hands[h])];
  }
  const auto image_left = [&](int h) { return extrema_[static_cast<std::size_t>(hands[h])].root_dx < 0; };
  float forced_dx[2] = {0, 0};  // != 0: the hand's side is set (a forearm across the body), not its root's
  bool across[2] = {false, false};
  if (hands[0] >= 0 && (hands[1] < 0 || image_left(0) == image_left(1)) && front >= 0) {
    // The other side's hand reaches across the body: its forearm lies in front of the trunk.
    extrema_[static_cast<std::size_t>(front)].role = Extremum::kHandCandidate;
    ++counts_.hand_candidates;
    hands[1] = front;
    tips[1] = extremum_node_[static_cast<std::size_t>(front)];
    forced_dx[1] = image_left(0) ? 0.15f : -0.15f;
    across[1] = true;
  } else if (hands[0] >= 0 && (hands[1] < 0 || image_left(0) == image_left(1))) {
    classify_roots(torso);
    const std::uint8_t missing = image_left(0) ? kRootImageRight : kRootImageLeft;
    float best = config_.min_hand_geodesic_m;
    std::int32_t node = -1;
    for (std::size_t k = 0; k < person_count_; ++k) {
      const std::uint32_t n = queue_[k];
      if (root_class_[n] == missing && geo_torso_[n] > best) best = geo_torso_[n], node = static_cast<std::int32_t>(n);
    }
    if (node >= 0) {
      trackable[1] = true;
      tips[1] = static_cast<std::uint32_t>(node);
      hands[1] = 1;  // found (not an extremum index from here on: tips[] holds the nodes)
    } else if (hands[1] >= 0) {
      hands[1] = -1;  // two on one side and nothing on the other: the second is a shoulder, no hand
    }
  }
  Vec3 hand[2] = {}, elbow[2] = {};
  float elbow_conf[2] = {0, 0}, root_x[2] = {0, 0};
  bool found[2] = {false, false};
  std::uint32_t used_tip[2] = {0xffffffffu, 0xffffffffu};
  int sides[2] = {-1, -1};
  for (int h = 0; h < 2; ++h) {
    if (hands[h] < 0) continue;
    const std::uint32_t tip = tips[h];
    const float* tip_root = &xyz_[3 * root_of(tip)];
    const float tip_root_dx = forced_dx[h] != 0 ? forced_dx[h] : tip_root[0] - torso[0];
    std::uint32_t chain_hand = tip, chain_elbow = tip;
    // The side by the root, for the arm's learned reach.
    const float rx = tip_root_dx;
    const std::size_t side = (config_.mirrored ? -rx : rx) < 0 ? 0 : 1;
    const float reach = config_.reach_slack_m > 0 ? learned_reach(side) : 0.0f;
    sides[h] = static_cast<int>(side);
    std::uint32_t cut = tip;
    if (reach > 0 && geo_torso_[tip] > reach + config_.reach_slack_m) {
      // An object held touches the hand: the path from its end to the hand crosses no seam (a hand held
      // towards the camera, cut off by its occluding edge, is reached across one and is no object).
      bool seam = false;
      while (pred_[cut] >= 0 && geo_torso_[cut] > reach) {
        const auto next = static_cast<std::uint32_t>(pred_[cut]);
        seam = seam || label_[next] != label_[cut];
        cut = next;
      }
      if (seam) cut = tip;
    }
    if (cut != tip) {
      // Farther out than this arm reaches: an object in the hand; the hand is where the path is at the reach.
      hand_centre(cut, hand[h], true);
      elbow_conf[h] = elbow_on_path(cut, hand[h], elbow[h]);
    } else if (arm_chain(tip, chain_hand, chain_elbow)) {
      // An object in the hand: the chain's joints.
      hand_centre(chain_hand, hand[h], true);
      const float* e = &xyz_[3 * chain_elbow];
      elbow[h][0] = e[0], elbow[h][1] = e[1], elbow[h][2] = e[2];
      elbow_conf[h] = 1.0f;
    } else {
      trackable[h] = forced_dx[h] == 0;
      hand_centre(tip, hand[h], false);
      elbow_conf[h] = elbow_on_path(tip, hand[h], elbow[h]);
    }
    behind(hand[h], config_.hand_depth_m);
    behind(elbow[h], config_.elbow_depth_m);
    root_x[h] = tip_root_dx + torso[0];
    found[h] = true;
    used_tip[h] = tip;
  }
  // The reaches remembered: one hand per side (two hands on one side: one of them is no hand).
  for (int h = 0; h < 2; ++h) {
    if (sides[h] < 0 || sides[h] == sides[1 - h]) continue;
    remember_reach(static_cast<std::size_t>(sides[h]), geo_torso_[tips[h]]);
  }
  behind(torso, config_.torso_depth_m);
  assign_and_smooth(hand, root_x, found, elbow, elbow_conf, used_tip, trackable, across, torso, out);
  return BodyStatus::kOk;
}

}  // namespace taskrec::body

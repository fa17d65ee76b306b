#include "algo/scene/scene.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::scene {

bool segment_hits_box(Vec3 a, Vec3 b, Vec3 lo, Vec3 hi, float margin) {
  // Slabs: the part of the segment's parameter range inside each axis' slab, intersected.
  float t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    const float l = lo[k] - margin, h = hi[k] + margin, d = b[k] - a[k];
    if (std::fabs(d) < 1e-9f) {
      if (a[k] < l || a[k] > h) return false;
      continue;
    }
    float u0 = (l - a[k]) / d, u1 = (h - a[k]) / d;
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    if (t0 > t1) return false;
  }
  return true;
}

float segment_distance(Vec3 p, Vec3 a, Vec3 u, float length) {
  const Vec3 d = p - a;
  const float t = std::clamp(dot(d, u), 0.0f, length);
  const Vec3 q{a.x + t * u.x, a.y + t * u.y, a.z + t * u.z};
  return distance(p, q);
}

bool is_person(const objects::Cluster& cl, const float* pts, std::size_t n, const objects::Plane& plane,
               const Skeleton& sk) {
  constexpr Joint kBones[4][2] = {{Joint::kTorso, Joint::kRightElbow}, {Joint::kRightElbow, Joint::kRightHand},
                                  {Joint::kTorso, Joint::kLeftElbow}, {Joint::kLeftElbow, Joint::kLeftHand}};
  bool body = false;
  for (const auto& bone : kBones) {
    const JointSample &qa = sk[bone[0]], &qb = sk[bone[1]];
    if (!qa.seen() && !qb.seen()) continue;
    // A joint that is not tracked leaves the other end alone: a point.
    const Vec3 from = qa.seen() ? qa.position() : qb.position();
    const Vec3 to = qb.seen() ? qb.position() : qa.position();
    body = body || segment_hits_box(from, to, cl.min, cl.max, kBoneMargin);
  }
  // The trunk below the torso joint: the joint is the trunk's centre, the hips are at about the table's
  // height, so a person leaning over the table's edge puts the belly into the table's clusters.
  const JointSample& t = sk[Joint::kTorso];
  if (!body && t.seen() && plane.found) {
    const float h = plane.distance(t.position());
    const float side = h >= 0 ? 1.0f : -1.0f;  // u: the normal turned away from the torso, to the plane
    const Vec3 u{-side * plane.a, -side * plane.b, -side * plane.c};
    const float length = std::min(std::fabs(h), kTrunkDrop);
    for (std::size_t i = 0; i < n && !body; ++i) {
      body = segment_distance(Vec3::from(&pts[3 * i]), t.position(), u, length) < kTrunkRadius;
    }
  }
  return body;
}

bool stands_on_table(const float* pts, std::size_t n, const objects::Plane& plane) {
  float lowest = 1e9f;
  for (std::size_t i = 0; i < n; ++i) lowest = std::min(lowest, plane.distance(&pts[3 * i]));
  return !(lowest > kMaxStandingGap);
}

Vec3 top_of(const float* pts, std::size_t n, const objects::Plane& plane, Vec3 centroid) {
  float highest = 0;
  for (std::size_t i = 0; i < n; ++i) highest = std::max(highest, plane.distance(&pts[3 * i]));
  double sum[3] = {0, 0, 0};
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (plane.distance(&pts[3 * i]) < highest - 0.02f) continue;
    for (std::size_t a = 0; a < 3; ++a) sum[a] += pts[3 * i + a];
    ++m;
  }
  Vec3 top = centroid;
  for (int a = 0; a < 3; ++a) {
    if (m) top[a] = static_cast<float>(sum[a] / static_cast<double>(m));
  }
  return top;
}

void shape_of(const float* pts, std::size_t n, Vec3 c, StaticVector<Vec3, capacity::kMaxTemplatePoints>& shape) {
  shape.clear();
  const std::size_t keep = std::min(n, shape.capacity());
  for (std::size_t i = 0; i < keep; ++i) {
    const std::size_t src = i * n / keep;
    shape.push_back({pts[3 * src] - c.x, pts[3 * src + 1] - c.y, pts[3 * src + 2] - c.z});
  }
}

std::size_t keep_hidden(const Scene& before, long carried, const PersonBoxes& person, Scene& next, bool& fits) {
  fits = true;
  std::size_t kept = 0;
  for (std::size_t n = 0; n < before.size(); ++n) {
    if (static_cast<long>(n) == carried) continue;
    const SceneObject& old = before[n].object;
    bool seen = false;
    for (std::size_t k = 0; k < next.size() && !seen; ++k) seen = distance(old.centroid, next[k].object.centroid) < kSameObject;
    if (seen) continue;
    bool hidden = false;
    for (const Box& b : person) {
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && old.centroid[a] > b.min[a] - 0.05f && old.centroid[a] < b.max[a] + 0.05f;
      hidden = hidden || inside;
    }
    if (!hidden) continue;
    if (!next.push_back(before[n])) {
      fits = false;
      break;
    }
    ++kept;
  }
  return kept;
}

bool find_put_down(const Scene& next, const Scene& before, long carried, long label, const Vec3* hand, Vec3& at) {
  if (label < 0) return false;
  for (const TableObject& t : next) {
    const SceneObject& o = t.object;
    if (o.label != label || o.p < kPutDownProbability) continue;
    if (hand && distance(o.centroid, *hand) < kPutDownFromHand) continue;
    bool new_place = true;
    for (std::size_t n = 0; n < before.size() && new_place; ++n) {
      if (static_cast<long>(n) == carried) continue;  // the carried object's own row
      new_place = distance(before[n].object.centroid, o.centroid) >= kPutDownNew;
    }
    if (!new_place) continue;
    at = o.centroid;
    return true;
  }
  return false;
}

long argmax(const double* v, std::size_t n, double& best) {
  long k = -1;
  best = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (v[i] > best) {
      best = v[i];
      k = static_cast<long>(i);
    }
  }
  return k;
}

}  // namespace taskrec::scene

#include "algo/body/depth_skeleton.hpp"
#include "algo/body/depth_skeleton_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace taskrec::body {

using detail::dist2;
using detail::kInf;

namespace {

// Attached components join across up to this many nodes: the ring of dropouts at an occluding edge (the
// Kinect reads nothing on many edge pixels) leaves a gap of a node or so between a hand and its forearm.
constexpr int kSeamRadius = 2;
// A step across a seam costs this many times its length, so that a path keeps to the surface where it can
// (an object in the hand reaches the torso along the arm, not by a jump to the chest behind it).
constexpr float kSeamCost = 2.0f;
constexpr int kDi[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
constexpr int kDj[8] = {-1, 0, 1, -1, 1, -1, 0, 1};

}  // namespace

BodyStatus DepthSkeleton::configure(const DepthSkeletonConfig& c, std::size_t width, std::size_t height) {
  configured_ = false;
  const bool ok = c.fx > 0 && c.fy > 0 && std::isfinite(c.cx) && std::isfinite(c.cy) && c.step >= 2 && c.step <= 16 &&
                  c.min_depth_m > 0 && c.max_depth_m > c.min_depth_m && c.max_edge_m > 0 && c.max_edge_m <= 0.5f &&
                  c.attach_edge_m >= c.max_edge_m && c.attach_edge_m <= 0.5f && c.max_attach_area_m2 >= 0 &&
                  c.shoulder_geodesic_m > 0 && c.upper_arm_m > 0 && c.object_slack_m >= 0 &&
                  c.reach_percentile >= 0 && c.reach_percentile <= 1 && c.reach_slack_m >= 0 &&
                  c.background_margin_m >= 0 && c.min_person_area_m2 > 0 && c.max_person_extent_m > 0 &&
                  c.torso_plateau > 0 && c.torso_plateau <= 1 && c.hand_window_m > 0 && c.forearm_m > 0 && c.extrema >= 3 &&
                  c.extrema <= capacity::kMaxGeodesicExtrema && c.smoothing > 0 && c.smoothing <= 1 &&
                  c.max_jump_m > 0 && c.track_gate_m >= 0 && c.across_front_m > 0 && width >= c.step && height >= c.step;
  if (!ok) return BodyStatus::kInvalidArgument;
  const std::size_t gw = width / c.step, gh = height / c.step;
  if (gw * gh > capacity::kMaxBodyGraphNodes) return BodyStatus::kInvalidArgument;
  config_ = c;
  width_ = width, height_ = height, gw_ = gw, gh_ = gh, nodes_ = gw * gh;
  xyz_.assign(3 * nodes_, 0.0f);
  background_z_.assign(nodes_, 0.0f);
  foreground_.assign(nodes_, 0);
  label_.assign(nodes_, 0);
  component_area_.assign(nodes_ + 1, 0.0f);
  attach_.assign(nodes_ + 1, 0);
  person_.assign(nodes_, 0);
  seam_.assign(nodes_, 0);
  queue_.assign(nodes_, 0);
  geo_torso_.assign(nodes_, kInf);
  pred_.assign(nodes_, -1);
  geo_multi_.assign(nodes_, kInf);
  heap_.assign(nodes_, 0);
  heap_pos_.assign(nodes_, -1);
  path_.assign(nodes_, 0);
  root_class_.assign(nodes_, kRootUnknown);
  background_frames_ = 0;
  configured_ = true;
  reset();
  return BodyStatus::kOk;
}

void DepthSkeleton::reset() {
  previous_ = Skeleton{};
  have_previous_ = false;
  unseen_ = {kHandMemoryFrames, kHandMemoryFrames};
  velocity_ = {};
  hidden_ = {0, 0};
  reach_count_ = {0, 0};
  reach_next_ = {0, 0};
}

// The arm's learned reach (see reach_percentile); 0 while fewer than 30 frames are remembered.
float DepthSkeleton::learned_reach(std::size_t side) {
  const std::size_t n = reach_count_[side];
  if (n < 30) return 0;
  std::copy(reach_[side].begin(), reach_[side].begin() + static_cast<std::ptrdiff_t>(n), reach_scratch_.begin());
  const auto k = static_cast<std::ptrdiff_t>(config_.reach_percentile * static_cast<float>(n - 1));
  std::nth_element(reach_scratch_.begin(), reach_scratch_.begin() + k, reach_scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  return reach_scratch_[static_cast<std::size_t>(k)];
}

void DepthSkeleton::remember_reach(std::size_t side, float geodesic_m) {
  reach_[side][reach_next_[side]] = geodesic_m;
  reach_next_[side] = (reach_next_[side] + 1) % capacity::kReachHistoryFrames;
  if (reach_count_[side] < capacity::kReachHistoryFrames) ++reach_count_[side];
}

void DepthSkeleton::clear_background() {
  for (float& z : background_z_) z = 0;
  background_frames_ = 0;
}

void DepthSkeleton::build_nodes(const std::uint16_t* depth) {
  const std::size_t s = config_.step, half = s / 2;
  const float min_z = config_.min_depth_m, max_z = config_.max_depth_m;
  const float ifx = 1.0f / config_.fx, ify = 1.0f / config_.fy;
  for (std::size_t i = 0; i < gh_; ++i) {
    const std::size_t v = i * s + half;
    const std::uint16_t* row = depth + v * width_;
    for (std::size_t j = 0; j < gw_; ++j) {
      const std::size_t u0 = j * s;
      std::size_t u = u0 + half;
      std::uint16_t d = row[u];
      // A hole at the block's centre: the first reading along the block's middle row.
      for (std::size_t k = 0; d == 0 && k < s; ++k) {
        u = u0 + k;
        d = row[u];
      }
      float* p = &xyz_[3 * (i * gw_ + j)];
      const float z = 0.001f * static_cast<float>(d);
      if (d == 0 || z < min_z || z > max_z) {
        p[0] = p[1] = p[2] = 0;
        continue;
      }
      p[0] = (static_cast<float>(u) - config_.cx) * z * ifx;
      p[1] = (static_cast<float>(v) - config_.cy) * z * ify;
      p[2] = z;
    }
  }
}

BodyStatus DepthSkeleton::learn_background(const std::uint16_t* depth_mm, std::size_t width, std::size_t height) {
  if (!configured_ || depth_mm == nullptr || width != width_ || height != height_) return BodyStatus::kInvalidArgument;
  build_nodes(depth_mm);
  for (std::size_t n = 0; n < nodes_; ++n) {
    const float z = xyz_[3 * n + 2];
    if (z > 0 && (background_z_[n] == 0 || z < background_z_[n])) background_z_[n] = z;
  }
  ++background_frames_;
  return BodyStatus::kOk;
}

void DepthSkeleton::project(float x, float y, float z, float& u, float& v) const {
  u = z > 0 ? config_.fx * x / z + config_.cx : -1;
  v = z > 0 ? config_.fy * y / z + config_.cy : -1;
}

bool DepthSkeleton::find_person() {
  const float edge2 = config_.max_edge_m * config_.max_edge_m;
  const float pixel_area = static_cast<float>(config_.step * config_.step) / (config_.fx * config_.fy);
  for (std::size_t n = 0; n < nodes_; ++n) label_[n] = 0;
  std::uint32_t next = 0, best = 0;
  float best_area = 0;
  for (std::size_t seed = 0; seed < nodes_; ++seed) {
    if (!foreground_[seed] || label_[seed] != 0) continue;
    const std::uint32_t l = ++next;
    std::size_t head = 0, tail = 0;
    queue_[tail++] = static_cast<std::uint32_t>(seed);
    label_[seed] = l;
    float area = 0, x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    while (head < tail) {
      const std::uint32_t n = queue_[head++];
      const float* p = &xyz_[3 * n];
      area += p[2] * p[2] * pixel_area;
      x0 = std::fmin(x0, p[0]), x1 = std::fmax(x1, p[0]);
      y0 = std::fmin(y0, p[1]), y1 = std::fmax(y1, p[1]);
      const int i = static_cast<int>(n / gw_), j = static_cast<int>(n % gw_);
      for (int k = 0; k < 8; ++k) {
        const int ii = i + kDi[k], jj = j + kDj[k];
        if (ii < 0 || jj < 0 || ii >= static_cast<int>(gh_) || jj >= static_cast<int>(gw_)) continue;
        const std::size_t m = static_cast<std::size_t>(ii) * gw_ + static_cast<std::size_t>(jj);
        if (!foreground_[m] || label_[m] != 0 || dist2(p, &xyz_[3 * m]) > edge2) continue;
        label_[m] = l;
        queue_[tail++] = static_cast<std::uint32_t>(m);
      }
    }
    component_area_[l] = area;
    attach_[l] = 0;
    const bool sized = area >= config_.min_person_area_m2 && x1 - x0 <= config_.max_person_extent_m &&
                       y1 - y0 <= config_.max_person_extent_m;
    if (sized && area > best_area) best = l, best_area = area;
  }
  counts_.components = next;
  person_label_ = best;
  counts_.person_area_m2 = best_area;
  if (best == 0) return false;
  // Small components in front of the person, beside it in the image: parts of it cut off by an occluding edge.
  // Three rounds: a hand cut from its forearm, the forearm cut from the upper arm.
  const float attach2 = config_.attach_edge_m * config_.attach_edge_m;
  attach_[best] = 1;
  for (int round = 0; round < 3; ++round)
  for (std::size_t n = 0; n < nodes_; ++n) {
    const std::uint32_t l = label_[n];
    if (l == 0 || l == best || attach_[l] || component_area_[l] > config_.max_attach_area_m2) continue;
    const float* p = &xyz_[3 * n];
    const int i = static_cast<int>(n / gw_), j = static_cast<int>(n % gw_);
    for (int di = -kSeamRadius; di <= kSeamRadius && !attach_[l]; ++di) {
      for (int dj = -kSeamRadius; dj <= kSeamRadius; ++dj) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= static_cast<int>(gh_) || jj >= static_cast<int>(gw_)) continue;
        const std::size_t m = static_cast<std::size_t>(ii) * gw_ + static_cast<std::size_t>(jj);
        if (label_[m] == 0 || label_[m] == l || !attach_[label_[m]]) continue;
        const float* q = &xyz_[3 * m];
        if (p[2] < q[2] && dist2(p, q) <= attach2) {
          attach_[l] = 1;
          break;
        }
      }
    }
  }
  // The person's nodes, listed once for every later pass.
  person_count_ = 0;
  for (std::size_t n = 0; n < nodes_; ++n) {
    const std::uint32_t l = label_[n];
    person_[n] = l != 0 && (l == best || attach_[l]);
    seam_[n] = 0;
    if (person_[n]) queue_[person_count_++] = static_cast<std::uint32_t>(n);
  }
  // Seams: person nodes with a node of another of the person's components near them; Dijkstra looks
  // across kSeamRadius there only.
  for (std::size_t k = 0; k < person_count_; ++k) {
    const std::uint32_t n = queue_[k];
    const int i = static_cast<int>(n / gw_), j = static_cast<int>(n % gw_);
    for (int di = -kSeamRadius; di <= kSeamRadius && !seam_[n]; ++di) {
      for (int dj = -kSeamRadius; dj <= kSeamRadius; ++dj) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= static_cast<int>(gh_) || jj >= static_cast<int>(gw_)) continue;
        const std::size_t m = static_cast<std::size_t>(ii) * gw_ + static_cast<std::size_t>(jj);
        if (person_[m] && label_[m] != label_[n]) {
          seam_[n] = 1;
          break;
        }
      }
    }
  }
  counts_.person_nodes = person_count_;
  return true;
}

// The torso: the middle of the trunk, its widest part. A distance transform over the person's nodes (chamfer,
// 1 and sqrt 2), zero on the silhouette, on depth edges inside it (an arm in front of the chest) and on the
// image border, in metres at each node's depth; the torso is the mean of the nodes within torso_plateau of
// the largest distance. The head and the arms are narrower than the trunk; a trunk cut by the table or by the
// image's bottom edge keeps its centre a half width above the cut.
void DepthSkeleton::find_torso(Vec3& t) {
  float* d = geo_multi_.data();  // free until find_extrema()
  const float edge2 = config_.max_edge_m * config_.max_edge_m;
  const int gw = static_cast<int>(gw_), gh = static_cast<int>(gh_);
  for (int i = 0; i < gh; ++i) {
    for (int j = 0; j < gw; ++j) {
      const std::size_t n = static_cast<std::size_t>(i * gw + j);
      if (!person_[n]) {
        d[n] = 0;
        continue;
      }
      bool boundary = i == 0 || j == 0 || i + 1 == gh || j + 1 == gw;
      for (int k = 0; k < 8 && !boundary; ++k) {
        const std::size_t m = static_cast<std::size_t>((i + kDi[k]) * gw + j + kDj[k]);
        boundary = !person_[m] || dist2(&xyz_[3 * n], &xyz_[3 * m]) > edge2;
      }
      d[n] = boundary ? 0.0f : kInf;
    }
  }
  constexpr float kDiag = 1.41421356f;
  for (int i = 1; i < gh - 1; ++i) {
    for (int j = 1; j < gw - 1; ++j) {
      float& v = d[i * gw + j];
      if (v == 0) continue;
      v = std::fmin(v, std::fmin(d[(i - 1) * gw + j] + 1, d[i * gw + j - 1] + 1));
      v = std::fmin(v, std::fmin(d[(i - 1) * gw + j - 1] + kDiag, d[(i - 1) * gw + j + 1] + kDiag));
    }
  }
  for (int i = gh - 2; i >= 1; --i) {
    for (int j = gw - 2; j >= 1; --j) {
      float& v = d[i * gw + j];
      if (v == 0) continue;
      v = std::fmin(v, std::fmin(d[(i + 1) * gw + j] + 1, d[i * gw + j + 1] + 1));
      v = std::fmin(v, std::fmin(d[(i + 1) * gw + j + 1] + kDiag, d[(i + 1) * gw + j - 1] + kDiag));
    }
  }
  // In metres: a node's width is step z / fx.
  const float scale = static_cast<float>(config_.step) / config_.fx;
  float best = 0;
  for (std::size_t k = 0; k < person_count_; ++k) {
    const std::uint32_t n = queue_[k];
    d[n] *= xyz_[3 * n + 2] * scale;
    best = std::fmax(best, d[n]);
  }
  const float floor = config_.torso_plateau * best;
  double sx = 0, sy = 0, sz = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < person_count_; ++k) {
    const std::uint32_t n = queue_[k];
    if (d[n] < floor) continue;
    const float* p = &xyz_[3 * n];
    sx += p[0], sy += p[1], sz += p[2];
    ++count;
  }
  const double inv = 1.0 / static_cast<double>(count);  // count >= 1: the node of the largest distance
  t[0] = static_cast<float>(sx * inv), t[1] = static_cast<float>(sy * inv), t[2] = static_cast<float>(sz * inv);
}

std::uint32_t DepthSkeleton::nearest_node(const Vec3& p) const {
  std::uint32_t best = queue_[0];
  float bd = kInf;
  for (std::size_t k = 0; k < person_count_; ++k) {
    const float d = dist2(&xyz_[3 * queue_[k]], p);
    if (d < bd) bd = d, best = queue_[k];
  }
  return best;
}

void DepthSkeleton::heap_push_or_decrease(std::uint32_t node, const float* dist) {
  std::size_t i;
  if (heap_pos_[node] < 0) {
    i = heap_size_++;
  } else {
    i = static_cast<std::size_t>(heap_pos_[node]);
  }
  // Sift up.
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (dist[heap_[parent]] <= dist[node]) break;
    heap_[i] = heap_[parent];
    heap_pos_[heap_[i]] = static_cast<std::int32_t>(i);
    i = parent;
  }
  heap_[i] = node;
  heap_pos_[node] = static_cast<std::int32_t>(i);
}

std::uint32_t DepthSkeleton::heap_pop(const float* dist) {
  const std::uint32_t top = heap_[0];
  heap_pos_[top] = -1;
  const std::uint32_t last = heap_[--heap_size_];
  if (heap_size_ > 0) {
    std::size_t i = 0;
    for (;;) {
      const std::size_t l = 2 * i + 1, r = l + 1;
      std::size_t m = i;
      float dm = dist[last];
      if (l < heap_size_ && dist[heap_[l]] < dm) m = l, dm = dist[heap_[l]];
      if (r < heap_size_ && dist[heap_[r]] < dm) m = r;
      if (m == i) break;
      heap_[i] = heap_[m];
      heap_pos_[heap_[i]] = static_cast<std::int32_t>(i);
      i = m;
    }
    heap_[i] = last;
    heap_pos_[last] = static_cast<std::int32_t>(i);
  }
  return top;
}

// Dijkstra over the person's nodes from `source`, lowering `dist` where the new source is nearer (the
// first call starts from dist = infinity). `pred` (may be null) receives the shortest-path tree.
bool DepthSkeleton::joined(std::uint32_t n, std::uint32_t m, float d2) const {
  const float e = label_[n] == label_[m] ? config_.max_edge_m : config_.attach_edge_m;
  return d2 <= e * e;
}

void DepthSkeleton::dijkstra(std::uint32_t source, float* dist, std::int32_t* pred) {
  heap_size_ = 0;
  dist[source] = 0;
  if (pred) pred[source] = -1;
  heap_push_or_decrease(source, dist);
  while (heap_size_ > 0) {
    const std::uint32_t n = heap_pop(dist);
    const float* p = &xyz_[3 * n];
    const int i = static_cast<int>(n / gw_), j = static_cast<int>(n % gw_);
    const float dn = dist[n];
    for (int k = 0; k < 8; ++k) {
      const int ii = i + kDi[k], jj = j + kDj[k];
      if (ii < 0 || jj < 0 || ii >= static_cast<int>(gh_) || jj >= static_cast<int>(gw_)) continue;
      const std::uint32_t m = static_cast<std::uint32_t>(ii) * static_cast<std::uint32_t>(gw_) + static_cast<std::uint32_t>(jj);
      if (!person_[m]) continue;
      const float d2 = dist2(p, &xyz_[3 * m]);
      if (!joined(n, m, d2)) continue;
      const float nd = dn + std::sqrt(d2);
      if (nd >= dist[m]) continue;
      dist[m] = nd;
      if (pred) pred[m] = static_cast<std::int32_t>(n);
      heap_push_or_decrease(m, dist);
    }
    if (!seam_[n]) continue;
    // Across the seam to the person's other components.
    for (int di = -kSeamRadius; di <= kSeamRadius; ++di) {
      for (int dj = -kSeamRadius; dj <= kSeamRadius; ++dj) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= static_cast<int>(gh_) || jj >= static_cast<int>(gw_)) continue;
        const std::uint32_t m = static_cast<std::uint32_t>(ii) * static_cast<std::uint32_t>(gw_) + static_cast<std::uint32_t>(jj);
        if (!person_[m] || label_[m] == label_[n]) continue;
        const float d2 = dist2(p, &xyz_[3 * m]);
        if (!joined(n, m, d2)) continue;
        const float nd = dn + kSeamCost * std::sqrt(d2);
        if (nd >= dist[m]) continue;
        dist[m] = nd;
        if (pred) pred[m] = static_cast<std::int32_t>(n);
        heap_push_or_decrease(m, dist);
      }
    }
  }
}

float DepthSkeleton::elbow_on_path(std::uint32_t hand_node, const Vec3& hand, Vec3& out) const {
  const float f2 = config_.forearm_m * config_.forearm_m;
  std::int32_t n = static_cast<std::int32_t>(hand_node);
  std::int32_t farthest = n;
  float fd = 0;
  while (n >= 0) {
    const float* p = &xyz_[3 * static_cast<std::size_t>(n)];
    const float d2 = dist2(p, hand);
    if (d2 >= f2) {
      out[0] = p[0], out[1] = p[1], out[2] = p[2];
      return 1.0f;
    }
    if (d2 > fd) fd = d2, farthest = n;
    n = pred_[static_cast<std::size_t>(n)];
  }
  // The whole path to the torso is shorter than a forearm (a hand at the chest): the farthest point on it.
  const float* p = &xyz_[3 * static_cast<std::size_t>(farthest)];
  out[0] = p[0], out[1] = p[1], out[2] = p[2];
  return 0.5f;
}

void DepthSkeleton::behind(Vec3& p, float depth_m) const {
  const float r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  if (r <= 0) return;
  const float s = (r + depth_m) / r;
  p[0] *= s, p[1] *= s, p[2] *= s;
}

}  // namespace taskrec::body

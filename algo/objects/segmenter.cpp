#include "algo/objects/segmenter.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::objects {

namespace {

bool in_range(float v, float lo, float hi) { return v >= lo && v <= hi; }  // false for NaN

// Voxel index of a coordinate along one axis, PCL's convention: floor(v / voxel) over absolute space, so
// voxel faces lie on multiples of the voxel size whatever the crop.
std::int64_t voxel_index(float v, float inv_voxel) { return static_cast<std::int64_t>(std::floor(v * inv_voxel)); }

}  // namespace

Status Segmenter::validate(const SegmenterConfig& c) {
  if (!in_range(c.voxel_m, 0.002f, 0.2f)) return Status::kInvalidArgument;
  if (!(c.plane_distance_m > 0.0f && c.plane_distance_m <= 0.2f)) return Status::kInvalidArgument;
  if (!(c.tolerance_m > 0.0f) ||
      c.tolerance_m > static_cast<float>(capacity::kMaxToleranceVoxels) * c.voxel_m * 1.0001f)
    return Status::kInvalidArgument;
  if (c.min_cluster_points < 1 || c.min_plane_points < 3) return Status::kInvalidArgument;
  if (c.ransac_iterations < 1 || c.ransac_iterations > capacity::kMaxRansacIterations)
    return Status::kInvalidArgument;
  if (c.refine_iterations > 10) return Status::kInvalidArgument;
  if (!(c.keep_fraction >= 0.0f && c.keep_fraction <= 1.0f)) return Status::kInvalidArgument;
  if (!(c.max_height_m > c.plane_distance_m)) return Status::kInvalidArgument;
  const float inv = 1.0f / c.voxel_m;
  for (int a = 0; a < 3; ++a) {
    if (!(c.crop_max[a] > c.crop_min[a])) return Status::kInvalidArgument;
    const std::int64_t span = voxel_index(c.crop_max[a], inv) - voxel_index(c.crop_min[a], inv) + 1;
    // Margin for the clustering's neighbour keys, which must not wrap into a real voxel's.
    const auto limit = static_cast<std::int64_t>(kVoxelAxisLimit - 2 * capacity::kMaxToleranceVoxels);
    if (span <= 0 || span >= limit) return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Segmenter::Segmenter(const SegmenterConfig& config)
    : config_(config),
      config_status_(validate(config)),
      voxels_(capacity::kVoxelHashSlots, VoxelHash::Layout::kBlocks),
      sum_(3 * capacity::kMaxVoxels),
      members_(capacity::kMaxVoxels),
      key_(capacity::kMaxVoxels),
      centroid_(3 * capacity::kMaxVoxels),
      object_voxels_(capacity::kObjectHashSlots, VoxelHash::Layout::kScattered),
      object_point_(capacity::kMaxObjectVoxels),
      parent_(capacity::kMaxObjectVoxels),
      component_(capacity::kMaxObjectVoxels),
      component_size_(capacity::kMaxObjectVoxels),
      component_sum_(3 * capacity::kMaxObjectVoxels),
      component_cluster_(capacity::kMaxObjectVoxels),
      point_cluster_(capacity::kMaxVoxels, -1) {
  if (config_status_ != Status::kOk) return;
  inv_voxel_ = 1.0f / config_.voxel_m;
  // Forward neighbours (the half of the cube after the centre in lexicographic order, so each pair of
  // voxels is examined once) whose nearest points can be within the tolerance.
  const int r = static_cast<int>(std::ceil(config_.tolerance_m / config_.voxel_m - 1e-4f));
  const double tol_voxels = static_cast<double>(config_.tolerance_m) / config_.voxel_m;
  for (int dx = -r; dx <= r; ++dx)
    for (int dy = -r; dy <= r; ++dy)
      for (int dz = -r; dz <= r; ++dz) {
        const bool forward = dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)));
        if (!forward) continue;
        double gap2 = 0;
        for (int d : {dx, dy, dz}) {
          const double g = std::max(0, std::abs(d) - 1);
          gap2 += g * g;
        }
        if (gap2 > tol_voxels * tol_voxels) continue;
        offset_key_[offset_count_++] = (static_cast<std::uint64_t>(static_cast<std::int64_t>(dx)) << (2 * kVoxelAxisBits)) +
                                       (static_cast<std::uint64_t>(static_cast<std::int64_t>(dy)) << kVoxelAxisBits) +
                                       static_cast<std::uint64_t>(static_cast<std::int64_t>(dz));
      }
}

Status Segmenter::segment(const float* xyz, std::size_t count) {
  const Status v = voxelize(xyz, count);
  if (v == Status::kInvalidArgument) return v;
  const Status p = fit_plane();
  const Status c = cluster();
  if (v != Status::kOk) return v;
  return p != Status::kOk ? p : c;
}

Status Segmenter::voxelize(const float* xyz, std::size_t count) {
  counts_ = SegmentationCounts{};
  if (plane_.found) previous_plane_ = plane_;
  plane_ = Plane{};
  cluster_count_ = 0;
  voxels_.clear();
  if (config_status_ != Status::kOk) return config_status_;
  const float* lo = config_.crop_min;
  const float* hi = config_.crop_max;
  // floor(p / voxel) - floor(crop_min / voxel) as a truncation of a non-negative value (the crop test
  // comes first), which is cheaper than std::floor per point.
  float base[3];
  for (int a = 0; a < 3; ++a) base[a] = static_cast<float>(voxel_index(lo[a], inv_voxel_));
  std::uint32_t n = 0;
  std::uint64_t last_key = ~std::uint64_t{0};
  std::uint32_t last = VoxelHash::kMissing;
  for (std::size_t i = 0; i < count; ++i) {
    const float* p = xyz + 3 * i;
    if (!(p[0] == p[0] && p[1] == p[1] && p[2] == p[2])) continue;  // NaN: a hole of an organised cloud
    ++counts_.input_points;
    if (!(in_range(p[0], lo[0], hi[0]) && in_range(p[1], lo[1], hi[1]) && in_range(p[2], lo[2], hi[2]))) continue;
    ++counts_.cropped_points;
    const auto index = [&](int a) {
      const float t = p[a] * inv_voxel_ - base[a];
      return t > 0.0f ? static_cast<std::uint32_t>(t) : 0u;
    };
    const std::uint64_t key = voxel_key(index(0), index(1), index(2));
    std::uint32_t v = last;
    if (key != last_key) {  // neighbouring pixels of an organised cloud often share a voxel
      bool inserted = false;
      v = n < capacity::kMaxVoxels ? voxels_.find_or_insert(key, n, inserted) : voxels_.find(key);
      if (v == VoxelHash::kMissing) {
        ++counts_.dropped_points;
        continue;
      }
      if (inserted) {
        sum_[3 * v] = sum_[3 * v + 1] = sum_[3 * v + 2] = 0.0f;
        members_[v] = 0;
        key_[v] = key;
        ++n;
      }
      last_key = key;
      last = v;
    }
    sum_[3 * v] += p[0];
    sum_[3 * v + 1] += p[1];
    sum_[3 * v + 2] += p[2];
    ++members_[v];
  }
  for (std::uint32_t v = 0; v < n; ++v) {
    const float inv = 1.0f / static_cast<float>(members_[v]);
    for (int a = 0; a < 3; ++a) centroid_[3 * v + a] = sum_[3 * v + a] * inv;
  }
  counts_.downsampled_points = n;
  return counts_.dropped_points ? Status::kCapacityExceeded : Status::kOk;
}

std::int32_t Segmenter::voxel_of(const float* p) const {
  const float* lo = config_.crop_min;
  const float* hi = config_.crop_max;
  if (!(in_range(p[0], lo[0], hi[0]) && in_range(p[1], lo[1], hi[1]) && in_range(p[2], lo[2], hi[2]))) return -1;
  std::uint32_t c[3];
  for (int a = 0; a < 3; ++a) {  // the same arithmetic as voxelize(), so the same point gives the same voxel
    const float t = p[a] * inv_voxel_ - static_cast<float>(voxel_index(lo[a], inv_voxel_));
    c[a] = t > 0.0f ? static_cast<std::uint32_t>(t) : 0u;
  }
  const std::uint32_t v = voxels_.find(voxel_key(c[0], c[1], c[2]));
  return v == VoxelHash::kMissing ? -1 : static_cast<std::int32_t>(v);
}

std::uint32_t Segmenter::find_root(std::uint32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

Status Segmenter::cluster() {
  cluster_count_ = 0;
  counts_.object_voxels = counts_.dropped_object_voxels = counts_.small_clusters = counts_.dropped_clusters = 0;
  object_voxels_.clear();
  const std::uint32_t n = counts_.downsampled_points;
  for (std::uint32_t i = 0; i < n; ++i) point_cluster_[i] = -1;
  if (config_status_ != Status::kOk) return config_status_;
  if (!plane_.found) return Status::kOk;  // no table, no objects on it

  // The voxels above the plane.
  std::uint32_t m = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const float h = plane_.distance(&centroid_[3 * i]);
    if (!(h > config_.plane_distance_m && h <= config_.max_height_m)) continue;
    bool inserted = false;
    if (m >= capacity::kMaxObjectVoxels || object_voxels_.find_or_insert(key_[i], m, inserted) == VoxelHash::kMissing) {
      ++counts_.dropped_object_voxels;
      continue;
    }
    object_point_[m] = i;
    parent_[m] = m;
    component_[m] = -1;
    ++m;
  }
  counts_.object_voxels = m;

  // Union of every pair of neighbouring voxels whose points are within the tolerance.
  const float tol2 = config_.tolerance_m * config_.tolerance_m;
  for (std::uint32_t j = 0; j < m; ++j) {
    const std::uint32_t pj = object_point_[j];
    const std::uint64_t key = key_[pj];
    const float* a = &centroid_[3 * pj];
    for (std::size_t o = 0; o < offset_count_; ++o) {
      // The packed key is linear in the coordinates; a neighbour off the grid gives a key that no voxel
      // has (validate() keeps kMaxToleranceVoxels of margin below 2^21 on every axis).
      const std::uint32_t k = object_voxels_.find(key + offset_key_[o]);
      if (k == VoxelHash::kMissing) continue;
      const float* b = &centroid_[3 * object_point_[k]];
      const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
      if (dx * dx + dy * dy + dz * dz > tol2) continue;
      const std::uint32_t rj = find_root(j), rk = find_root(k);
      if (rj != rk) parent_[rj < rk ? rk : rj] = rj < rk ? rj : rk;  // the smaller index is the root
    }
  }

  // Components, numbered in the order of their first voxel.
  std::uint32_t components = 0;
  for (std::uint32_t j = 0; j < m; ++j) {
    const std::uint32_t r = find_root(j);
    if (component_[r] < 0) {
      component_[r] = static_cast<std::int32_t>(components);
      component_size_[components] = 0;
      component_sum_[3 * components] = component_sum_[3 * components + 1] = component_sum_[3 * components + 2] = 0;
      ++components;
    }
    const auto cj = static_cast<std::uint32_t>(component_[r]);
    ++component_size_[cj];
    for (int a = 0; a < 3; ++a) component_sum_[3 * cj + a] += centroid_[3 * object_point_[j] + a];
  }

  // Keep the largest kMaxClusters components of at least the minimum size, largest first (ties: first seen).
  for (std::uint32_t cj = 0; cj < components; ++cj) {
    component_cluster_[cj] = -1;
    const std::uint32_t size = component_size_[cj];
    if (size < config_.min_cluster_points) {
      ++counts_.small_clusters;
      continue;
    }
    std::size_t at = cluster_count_;
    while (at > 0 && clusters_[at - 1].points < size) --at;
    if (at >= capacity::kMaxClusters) {
      ++counts_.dropped_clusters;
      continue;
    }
    if (cluster_count_ == capacity::kMaxClusters) {
      ++counts_.dropped_clusters;
      --cluster_count_;
    }
    for (std::size_t k = cluster_count_; k > at; --k) {
      clusters_[k] = clusters_[k - 1];
      cluster_component_[k] = cluster_component_[k - 1];
    }
    Cluster& out = clusters_[at];
    out = Cluster{};
    out.points = size;
    for (int a = 0; a < 3; ++a) out.centroid[a] = static_cast<float>(component_sum_[3 * cj + a] / size);
    cluster_component_[at] = static_cast<std::int32_t>(cj);
    ++cluster_count_;
  }
  for (std::size_t k = 0; k < cluster_count_; ++k) {
    component_cluster_[static_cast<std::size_t>(cluster_component_[k])] = static_cast<std::int32_t>(k);
    for (int a = 0; a < 3; ++a) {
      clusters_[k].min[a] = clusters_[k].centroid[a];
      clusters_[k].max[a] = clusters_[k].centroid[a];
    }
  }
  for (std::uint32_t j = 0; j < m; ++j) {
    const std::int32_t k = component_cluster_[static_cast<std::size_t>(component_[find_root(j)])];
    if (k < 0) continue;
    const std::uint32_t pj = object_point_[j];
    point_cluster_[pj] = k;
    Cluster& c = clusters_[static_cast<std::size_t>(k)];
    for (int a = 0; a < 3; ++a) {
      c.min[a] = std::min(c.min[a], centroid_[3 * pj + a]);
      c.max[a] = std::max(c.max[a], centroid_[3 * pj + a]);
    }
  }
  return counts_.dropped_object_voxels || counts_.dropped_clusters ? Status::kCapacityExceeded : Status::kOk;
}

}  // namespace taskrec::objects

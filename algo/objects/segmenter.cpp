// The segmenter: settings, the unorganised voxel grid (voxelize) and the clustering shared by both paths.
#include "algo/objects/segmenter.hpp"
#include "algo/objects/segmenter_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace taskrec::objects {

namespace {

using segmenter_kernels::in_range;
using segmenter_kernels::kRowStride;
using segmenter_kernels::RunSum;
using segmenter_kernels::voxel_index;
#if defined(__SSE2__)
using segmenter_kernels::load4_xyz;
#endif
#if defined(TASKREC_VOXEL_AVX2)
using segmenter_kernels::load8_xyz;

// chunk_keys() eight points at a time with AVX2 (chosen at run time: the build targets plain x86-64): the
// same float operations per point as the SSE2 and scalar paths, so the same keys. Returns how many points
// it did, a multiple of 8.
__attribute__((target("avx2"))) std::size_t keys_avx2(const float* p, std::size_t count, std::uint64_t* keys,
                                                      Vec3 lo, Vec3 hi, Vec3 base, float inv_voxel,
                                                      std::uint32_t& finite, std::uint32_t& cropped) {
  const __m256 lo0 = _mm256_set1_ps(lo[0]), lo1 = _mm256_set1_ps(lo[1]), lo2 = _mm256_set1_ps(lo[2]);
  const __m256 hi0 = _mm256_set1_ps(hi[0]), hi1 = _mm256_set1_ps(hi[1]), hi2 = _mm256_set1_ps(hi[2]);
  const __m256 b0 = _mm256_set1_ps(base[0]), b1 = _mm256_set1_ps(base[1]), b2 = _mm256_set1_ps(base[2]);
  const __m256 inv = _mm256_set1_ps(inv_voxel), zero = _mm256_setzero_ps();
  const __m256i ones = _mm256_set1_epi32(-1);
  __m256i finite8 = _mm256_setzero_si256(), cropped8 = _mm256_setzero_si256();  // per lane
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    __m256 x, y, z;
    load8_xyz(p + 3 * i, x, y, z);
    const __m256 fin = _mm256_and_ps(_mm256_cmp_ps(x, y, _CMP_ORD_Q), _mm256_cmp_ps(z, z, _CMP_ORD_Q));
    const __m256 in_x = _mm256_and_ps(_mm256_cmp_ps(x, lo0, _CMP_GE_OQ), _mm256_cmp_ps(x, hi0, _CMP_LE_OQ));
    const __m256 in_y = _mm256_and_ps(_mm256_cmp_ps(y, lo1, _CMP_GE_OQ), _mm256_cmp_ps(y, hi1, _CMP_LE_OQ));
    const __m256 in_z = _mm256_and_ps(_mm256_cmp_ps(z, lo2, _CMP_GE_OQ), _mm256_cmp_ps(z, hi2, _CMP_LE_OQ));
    const __m256i in = _mm256_castps_si256(_mm256_and_ps(in_x, _mm256_and_ps(in_y, in_z)));
    finite8 = _mm256_sub_epi32(finite8, _mm256_castps_si256(fin));
    cropped8 = _mm256_sub_epi32(cropped8, in);
    const __m256i ix = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(x, inv), b0), zero));
    const __m256i iy = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(y, inv), b1), zero));
    const __m256i iz = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(z, inv), b2), zero));
    const __m256i out = _mm256_xor_si256(in, ones);
    const __m256i high = _mm256_or_si256(
        _mm256_or_si256(_mm256_slli_epi32(ix, 2 * kVoxelAxisBits - 32), _mm256_srli_epi32(iy, 32 - kVoxelAxisBits)), out);
    const __m256i low = _mm256_or_si256(_mm256_or_si256(_mm256_slli_epi32(iy, kVoxelAxisBits), iz), out);
    const __m256i k0145 = _mm256_unpacklo_epi32(low, high), k2367 = _mm256_unpackhi_epi32(low, high);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + i), _mm256_permute2x128_si256(k0145, k2367, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + i + 4), _mm256_permute2x128_si256(k0145, k2367, 0x31));
  }
  alignas(32) std::uint32_t f8[8], c8[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(f8), finite8);
  _mm256_store_si256(reinterpret_cast<__m256i*>(c8), cropped8);
  for (int k = 0; k < 8; ++k) finite += f8[k], cropped += c8[k];
  return i;
}
#endif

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
  if (c.max_voxels < 64 || c.max_voxels > capacity::kMaxVoxels) return Status::kInvalidArgument;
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

namespace {

// The hash's slots for `voxels`: twice as many, a power of two (at most half full), as kVoxelHashSlots is
// for kMaxVoxels.
std::size_t hash_slots(std::size_t voxels) {
  std::size_t slots = 64;
  while (slots < 2 * voxels) slots *= 2;
  return slots;
}

// The voxel capacity the buffers are sized for: the configured one when the settings are valid.
std::uint32_t voxel_capacity(const SegmenterConfig& c) {
  return Segmenter::validate(c) == Status::kOk ? c.max_voxels : 64u;
}

}  // namespace

Segmenter::Segmenter(const SegmenterConfig& config)
    : config_(config),
      config_status_(validate(config)),
      voxels_(hash_slots(voxel_capacity(config)), VoxelHash::Layout::kBlocks),
      small_voxels_(capacity::kSmallVoxelHashSlots),
      max_voxels_(voxel_capacity(config)),
      sum_(4 * std::size_t{max_voxels_}),
      members_(max_voxels_),
      key_(max_voxels_),
      centroid_(3 * std::size_t{max_voxels_}),
      score_xyz_(3 * capacity::kRansacScoringPoints),
      sample_(3 * capacity::kMaxPlaneSamples),
      band_mask_(capacity::kVoxelChunk / 8),
      row_voxel_(2 * kRowStride, kNoVoxel),
      row_key_(2 * kRowStride),
      edges_(capacity::kMaxImageEdges),
      object_of_(max_voxels_),
      object_point_(capacity::kMaxObjectVoxels),
      sorted_(capacity::kMaxObjectVoxels + 1),
      parent_(capacity::kMaxObjectVoxels),
      component_(capacity::kMaxObjectVoxels),
      component_size_(capacity::kMaxObjectVoxels),
      component_sum_(3 * capacity::kMaxObjectVoxels),
      component_cluster_(capacity::kMaxObjectVoxels),
      point_cluster_(max_voxels_, -1),
      chunk_key_(capacity::kVoxelChunk) {
  if (config_status_ != Status::kOk) return;
  inv_voxel_ = 1.0f / config_.voxel_m;
  band_margin_ = kBandMargin * config_.voxel_m;
#if defined(TASKREC_VOXEL_AVX2)
  avx2_ = __builtin_cpu_supports("avx2");
#endif
  // floor(p / voxel) - floor(crop_min / voxel) as a truncation of a non-negative value (the crop test
  // comes first), which is cheaper than std::floor per point.
  for (int a = 0; a < 3; ++a) base_[a] = static_cast<float>(voxel_index(config_.crop_min[a], inv_voxel_));
  // Forward neighbours (the half of the cube after the centre in lexicographic order, so each pair of
  // voxels is examined once) whose nearest points can be within the tolerance, as columns: for each
  // (dx, dy), the interval of dz. The gap between the voxels grows with |dz|, so the neighbours of one
  // column are an interval; in the column dx = dy = 0 only dz > 0 is forward.
  const int r = static_cast<int>(std::ceil(config_.tolerance_m / config_.voxel_m - 1e-4f));
  const double tol_voxels = static_cast<double>(config_.tolerance_m) / config_.voxel_m;
  const auto gap2 = [](int dx, int dy, int dz) {
    double g2 = 0;
    for (int d : {dx, dy, dz}) {
      const double g = std::max(0, std::abs(d) - 1);
      g2 += g * g;
    }
    return g2;
  };
  const auto key_offset = [](int dx, int dy, int dz) {
    return static_cast<std::int64_t>(dx) * (std::int64_t{1} << (2 * kVoxelAxisBits)) +
           static_cast<std::int64_t>(dy) * (std::int64_t{1} << kVoxelAxisBits) + dz;
  };
  for (int dx = 0; dx <= r; ++dx)
    for (int dy = dx == 0 ? 0 : -r; dy <= r; ++dy) {
      int dz_max = -1;
      while (dz_max < r && gap2(dx, dy, dz_max + 1) <= tol_voxels * tol_voxels) ++dz_max;
      const int dz_min = dx == 0 && dy == 0 ? 1 : -dz_max;
      if (dz_max < dz_min) continue;
      columns_[column_count_++] = NeighbourColumn{key_offset(dx, dy, dz_min), key_offset(dx, dy, dz_max)};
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

// The voxel keys of `count` points at `p`, kNoKey for a NaN point or one outside the crop; the counts of
// finite and of cropped points are added to `finite` and `cropped`. The arithmetic is the same as
// voxel_of()'s: t = p * inv_voxel - base rounded to float, and the index max(t, 0) truncated.
void Segmenter::chunk_keys(const float* p, std::size_t count, std::uint64_t* keys, std::uint32_t& finite,
                           std::uint32_t& cropped) const {
  const Vec3 lo = config_.crop_min;
  const Vec3 hi = config_.crop_max;
  std::size_t i = 0;
#if defined(TASKREC_VOXEL_AVX2)
  if (avx2_) i = keys_avx2(p, count, keys, lo, hi, base_, inv_voxel_, finite, cropped);
#endif
#if defined(__SSE2__)
  // Four points at a time: their 12 floats transposed to x, y and z vectors.
  const __m128 lo0 = _mm_set1_ps(lo[0]), lo1 = _mm_set1_ps(lo[1]), lo2 = _mm_set1_ps(lo[2]);
  const __m128 hi0 = _mm_set1_ps(hi[0]), hi1 = _mm_set1_ps(hi[1]), hi2 = _mm_set1_ps(hi[2]);
  const __m128 b0 = _mm_set1_ps(base_[0]), b1 = _mm_set1_ps(base_[1]), b2 = _mm_set1_ps(base_[2]);
  const __m128 inv = _mm_set1_ps(inv_voxel_), zero = _mm_setzero_ps();
  __m128i finite4 = _mm_setzero_si128(), cropped4 = _mm_setzero_si128();  // per lane
  for (; i + 4 <= count; i += 4) {
    __m128 x, y, z;
    load4_xyz(p + 3 * i, x, y, z);
    const __m128 fin = _mm_and_ps(_mm_cmpord_ps(x, y), _mm_cmpord_ps(z, z));  // ordered: neither is NaN
    // Comparisons with NaN are false: a NaN point is never inside.
    const __m128 in_x = _mm_and_ps(_mm_cmpge_ps(x, lo0), _mm_cmple_ps(x, hi0));
    const __m128 in_y = _mm_and_ps(_mm_cmpge_ps(y, lo1), _mm_cmple_ps(y, hi1));
    const __m128 in_z = _mm_and_ps(_mm_cmpge_ps(z, lo2), _mm_cmple_ps(z, hi2));
    const __m128i in = _mm_castps_si128(_mm_and_ps(in_x, _mm_and_ps(in_y, in_z)));
    finite4 = _mm_sub_epi32(finite4, _mm_castps_si128(fin));  // a true lane is -1
    cropped4 = _mm_sub_epi32(cropped4, in);
    const __m128i ix = _mm_cvttps_epi32(_mm_max_ps(_mm_sub_ps(_mm_mul_ps(x, inv), b0), zero));
    const __m128i iy = _mm_cvttps_epi32(_mm_max_ps(_mm_sub_ps(_mm_mul_ps(y, inv), b1), zero));
    const __m128i iz = _mm_cvttps_epi32(_mm_max_ps(_mm_sub_ps(_mm_mul_ps(z, inv), b2), zero));
    // The keys ix << 42 | iy << 21 | iz (indices below 2^21) as their high and low 32 bits, all ones
    // (kNoKey) where not inside, interleaved into two pairs of 64-bit lanes.
    const __m128i out = _mm_xor_si128(in, _mm_set1_epi32(-1));
    const __m128i high = _mm_or_si128(_mm_or_si128(_mm_slli_epi32(ix, 2 * kVoxelAxisBits - 32), _mm_srli_epi32(iy, 32 - kVoxelAxisBits)), out);
    const __m128i low = _mm_or_si128(_mm_or_si128(_mm_slli_epi32(iy, kVoxelAxisBits), iz), out);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(keys + i), _mm_unpacklo_epi32(low, high));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(keys + i + 2), _mm_unpackhi_epi32(low, high));
  }
  alignas(16) std::uint32_t f4[4], c4[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(f4), finite4);
  _mm_store_si128(reinterpret_cast<__m128i*>(c4), cropped4);
  finite += f4[0] + f4[1] + f4[2] + f4[3];
  cropped += c4[0] + c4[1] + c4[2] + c4[3];
#endif
  for (; i < count; ++i) {
    const float* q = p + 3 * i;
    keys[i] = kNoKey;
    if (!(q[0] == q[0] && q[1] == q[1] && q[2] == q[2])) continue;  // NaN: a hole of an organised cloud
    ++finite;
    if (!(in_range(q[0], lo[0], hi[0]) && in_range(q[1], lo[1], hi[1]) && in_range(q[2], lo[2], hi[2]))) continue;
    ++cropped;
    const auto index = [&](int a) {
      const float t = q[a] * inv_voxel_ - base_[a];
      return t > 0.0f ? static_cast<std::uint32_t>(t) : 0u;
    };
    keys[i] = voxel_key(index(0), index(1), index(2));
  }
}

void Segmenter::set_avx2(bool on) {
#if defined(TASKREC_VOXEL_AVX2)
  avx2_ = on && __builtin_cpu_supports("avx2");
#else
  (void)on;
#endif
}

void Segmenter::begin_frame() {
  counts_ = SegmentationCounts{};
  if (plane_.found) previous_plane_ = plane_;
  plane_ = Plane{};
  cluster_count_ = 0;
  edge_count_ = 0;
  edges_valid_ = false;
  voxels_.clear();
  active_ = &voxels_;
  active_small_ = nullptr;
}

Status Segmenter::voxelize(const float* xyz, std::size_t count) {
  begin_frame();
  if (config_status_ != Status::kOk) return config_status_;
  // The points go in chunks of kVoxelChunk: first the keys of a chunk's points, four at a time, then the
  // points into their voxels. A run of consecutive points in one voxel (neighbouring pixels of an
  // organised cloud mostly share one) looks it up once, its sums and count staying in registers until
  // the run ends (RunSum). Each voxel's sums still receive its points in point order, so the centroids
  // are the same to the bit as with one lookup and one addition in memory per point.
  std::uint64_t* key = chunk_key_.data();
  const float* const end = xyz + 3 * count;
  std::uint32_t n = 0;
  constexpr std::uint64_t kNoRun = kNoKey - 1;  // no run yet, or the last point was dropped; not a key either
  std::uint64_t run_key = kNoRun;
  std::uint32_t run = 0;
  RunSum sum;
  std::uint32_t members = 0;
  for (std::size_t c = 0; c < count; c += capacity::kVoxelChunk) {
    const std::size_t len = std::min(capacity::kVoxelChunk, count - c);
    const float* p = xyz + 3 * c;
    chunk_keys(p, len, key, counts_.input_points, counts_.cropped_points);
    for (std::size_t u = 0; u < len; ++u) {
      const std::uint64_t k = key[u];
      if (k != run_key) {
        if (k == kNoKey) continue;  // NaN or outside the crop
        if (run_key != kNoRun) {
          sum.store(&sum_[4 * run]);
          members_[run] = members;
        }
        bool inserted = false;
        const std::uint32_t v = n < max_voxels_ ? voxels_.find_or_insert(k, n, inserted) : voxels_.find(k);
        if (v == VoxelHash::kMissing) {  // the grid is full: the point is dropped
          ++counts_.dropped_points;
          run_key = kNoRun;
          continue;
        }
        if (inserted) {
          sum.zero();
          members = 0;
          key_[v] = k;
          ++n;
        } else {
          sum.load(&sum_[4 * v]);
          members = members_[v];
        }
        run_key = k;
        run = v;
      }
      sum.add(p + 3 * u, end);
      ++members;
    }
  }
  if (run_key != kNoRun) {
    sum.store(&sum_[4 * run]);
    members_[run] = members;
  }
  for (std::uint32_t v = 0; v < n; ++v) {
    const float inv = 1.0f / static_cast<float>(members_[v]);
    for (int a = 0; a < 3; ++a) centroid_[3 * v + a] = sum_[4 * v + a] * inv;
  }
  counts_.downsampled_points = n;
  return counts_.dropped_points ? Status::kCapacityExceeded : Status::kOk;
}

std::int32_t Segmenter::voxel_of(const float* p) const {
  const Vec3 lo = config_.crop_min;
  const Vec3 hi = config_.crop_max;
  if (!(in_range(p[0], lo[0], hi[0]) && in_range(p[1], lo[1], hi[1]) && in_range(p[2], lo[2], hi[2]))) return -1;
  std::uint32_t c[3];
  for (int a = 0; a < 3; ++a) {  // the same arithmetic as voxelize(), so the same point gives the same voxel
    const float t = p[a] * inv_voxel_ - base_[a];
    c[a] = t > 0.0f ? static_cast<std::uint32_t>(t) : 0u;
  }
  return voxel_of_key(voxel_key(c[0], c[1], c[2]));
}

// Union of every pair of neighbouring object voxels whose points are within the tolerance (any cloud).
void Segmenter::join_sorted_neighbours(std::uint32_t m) {
  // Union of every pair of neighbouring voxels whose points are within the tolerance. The object voxels
  // sorted by key (x, then y, then z): the neighbours of a voxel in one column (dx, dy) are the voxels
  // whose keys lie between its key plus the column's first and last offsets, consecutive in that order,
  // and these bounds only grow from one voxel to the next. So each column keeps a cursor that moves
  // forward through the sorted voxels, and no voxel is looked up in a hash (most neighbours of a voxel
  // are empty space, and each lookup of one cost a hash probe and a mispredicted branch). The packed key
  // is linear in the coordinates; a neighbour off the grid has a key that no voxel has (validate() keeps
  // kMaxToleranceVoxels of margin below 2^21 on every axis). The root of a component is its smallest
  // voxel index whatever the order of the unions, so the components are those of the hash version.
  std::sort(sorted_.begin(), sorted_.begin() + m,
            [](const SortedVoxel& x, const SortedVoxel& y) { return x.key < y.key; });
  sorted_[m] = SortedVoxel{std::numeric_limits<std::int64_t>::max(), 0, {0, 0, 0}};  // above every key
  std::uint32_t cursor[capacity::kMaxNeighbourColumns] = {};
  const float tol2 = config_.tolerance_m * config_.tolerance_m;
  for (std::uint32_t t = 0; t < m; ++t) {
    const std::int64_t key = sorted_[t].key;
    const std::uint32_t j = sorted_[t].index;
    const Vec3& a = sorted_[t].centroid;
    std::uint32_t rj = find_root(j);  // kept up to date through this voxel's own unions
    for (std::size_t c = 0; c < column_count_; ++c) {
      const std::int64_t first = key + columns_[c].first, last = key + columns_[c].last;
      std::uint32_t q = cursor[c];
      while (sorted_[q].key < first) ++q;  // the sentinel after the last voxel stops both loops
      cursor[c] = q;
      for (; sorted_[q].key <= last; ++q) {
        const Vec3& b = sorted_[q].centroid;
        const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
        if (dx * dx + dy * dy + dz * dz > tol2) continue;
        const std::uint32_t rk = find_root(sorted_[q].index);
        if (rj == rk) continue;
        if (rj < rk) {  // the smaller index is the root
          parent_[rk] = rj;
        } else {
          parent_[rj] = rk;
          rj = rk;
        }
      }
    }
  }

}

// Union of the object voxels of neighbouring pixels (the edges voxelize_above() listed) whose points are
// within the tolerance: organised Euclidean clustering (Trevor et al. 2013) on the voxels, so a component

Status Segmenter::cluster() {
  cluster_count_ = 0;
  counts_.object_voxels = counts_.dropped_object_voxels = counts_.small_clusters = counts_.dropped_clusters = 0;
  const std::uint32_t n = counts_.downsampled_points;
  for (std::uint32_t i = 0; i < n; ++i) point_cluster_[i] = -1;
  if (config_status_ != Status::kOk) return config_status_;
  if (!plane_.found) return Status::kOk;  // no table, no objects on it

  // The voxels above the plane.
  // A voxel is written as the next object voxel always, and kept by advancing the count: about a third of
  // the voxels are the table's edge, in no order, and a branch on each was mispredicted as often.
  std::uint32_t m = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const float* c = &centroid_[3 * i];
    const float h = plane_.distance(c);
    const bool above = h > config_.plane_distance_m && h <= config_.max_height_m;
    if (m >= capacity::kMaxObjectVoxels) {
      object_of_[i] = kNoVoxel;
      counts_.dropped_object_voxels += above;
      continue;
    }
    object_of_[i] = above ? m : kNoVoxel;
    object_point_[m] = i;
    if (!edges_valid_) sorted_[m] = SortedVoxel{static_cast<std::int64_t>(key_[i]), m, {c[0], c[1], c[2]}};
    parent_[m] = m;
    component_[m] = -1;
    m += above;
  }
  counts_.object_voxels = m;
  if (edges_valid_) {
    join_image_neighbours();
  } else {
    join_sorted_neighbours(m);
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
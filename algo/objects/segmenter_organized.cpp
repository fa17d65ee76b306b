// The segmenter's organised path: the band mask and voxelize_above() with its image adjacency.
#include "algo/objects/segmenter.hpp"
#include "algo/objects/segmenter_kernels.hpp"
#include "algo/objects/segmenter_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace taskrec::objects {

namespace {

using segmenter_kernels::in_range;
using segmenter_kernels::kRowPad;
using segmenter_kernels::kRowStride;
using segmenter_rows::fill_row;
using segmenter_rows::kRowGroupWords;
using segmenter_rows::mark_busy;
using segmenter_rows::mark_run;
using segmenter_rows::row_edges;
using segmenter_kernels::RunSum;
// Words of one bit per pixel of a chunk of a row.
constexpr std::size_t kChunkWords = capacity::kVoxelChunk / 64;
static_assert(capacity::kVoxelChunk % 64 == 0, "a chunk is whole words of pixel bits");

// The runs of a chunk of `len` pixels: maximal sequences of consecutive kept pixels (bit j of mask[k]:
// pixel 8k + j) whose voxel keys are equal, as bit sets of their first and of their last pixels. A run
// of one pixel is in both. Returns the number of words. `keys` holds the key of every kept pixel; the
// other entries are read but never decide.
std::size_t run_bounds(const std::uint8_t* mask, const std::uint64_t* keys, std::size_t len, std::uint64_t* first,
                       std::uint64_t* last) {
  const std::size_t groups = (len + 7) / 8, words = (len + 63) / 64;
  std::uint64_t kept[kChunkWords] = {}, same[kChunkWords] = {};  // kept; in the voxel of the pixel before
  for (std::size_t g = 0; g < groups; ++g) {
    const unsigned bits = mask[g];
    if (bits == 0) continue;
    const std::uint64_t* k = keys + 8 * g;
    unsigned eq = g > 0 && k[0] == k[-1];
    for (unsigned j = 1; j < 8; ++j) eq |= static_cast<unsigned>(k[j] == k[j - 1]) << j;
    kept[g / 8] |= std::uint64_t{bits} << (8 * (g % 8));
    same[g / 8] |= std::uint64_t{eq} << (8 * (g % 8));
  }
  for (std::size_t w = 0; w < words; ++w) {  // the pixel before must be kept too (its key may be stale)
    same[w] &= kept[w] & (kept[w] << 1 | (w > 0 ? kept[w - 1] >> 63 : 0));
  }
  for (std::size_t w = 0; w < words; ++w) {
    first[w] = kept[w] & ~same[w];
    const std::uint64_t next_same = same[w] >> 1 | (w + 1 < words ? same[w + 1] << 63 : 0);
    last[w] = kept[w] & ~next_same;
  }
  return words;
}

// The set bits of a bit set in ascending order.
class BitCursor {
 public:
  BitCursor(const std::uint64_t* words, std::size_t count) : words_(words), count_(count), bits_(count ? words[0] : 0) {}
  bool next(std::size_t& at) {
    while (bits_ == 0) {
      if (++word_ >= count_) return false;
      bits_ = words_[word_];
    }
    at = 64 * word_ + static_cast<std::size_t>(__builtin_ctzll(bits_));
    bits_ &= bits_ - 1;
    return true;
  }

 private:
  const std::uint64_t* words_;
  std::size_t count_;
  std::size_t word_ = 0;
  std::uint64_t bits_;
};

// The `count` consecutive points at `p` (of a cloud ending at `end`) added to a voxel's sums, one after
// the other in point order: the same float additions as one point at a time. A run of at most eight
// points (most runs: 3.2 pixels on average) is summed without a branch on its length: eight additions,
// the points past the run's end replaced by -0.0, which leaves every sum as it is (x + -0.0 = x for every
// float x, +0.0 and NaN included), so that the loop's end is not mispredicted.
void add_run(float* sums, const float* p, std::size_t count, const float* end) {
#if defined(__SSE2__)
  if (count <= 8 && p + 3 * 7 + 4 <= end) {
    __m128 s = _mm_loadu_ps(sums);
    const __m128 neg0 = _mm_set1_ps(-0.0f);
    for (std::size_t i = 0; i < 8; ++i) {
      const __m128 in = _mm_castsi128_ps(_mm_set1_epi32(-static_cast<int>(i < count)));
      s = _mm_add_ps(s, _mm_or_ps(_mm_and_ps(in, _mm_loadu_ps(p + 3 * i)), _mm_andnot_ps(in, neg0)));
    }
    _mm_storeu_ps(sums, s);
    return;
  }
#endif
  RunSum s;
  s.load(sums);
  for (std::size_t i = 0; i < count; ++i) s.add(p + 3 * i, end);
  s.store(sums);
}

#if defined(__SSE2__)
using segmenter_kernels::load4_xyz;

// The band and crop tests of four points (Plane::distance's operations in its order): bit j for point j;
// `fin` gets the bits of the finite ones.
inline unsigned band_bits4(const float* q, Vec3 lo, Vec3 hi, const float* band, unsigned& fin) {
  __m128 x, y, z;
  load4_xyz(q, x, y, z);
  fin = static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(_mm_cmpord_ps(x, y), _mm_cmpord_ps(z, z))));
  const __m128 h = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, _mm_set1_ps(band[0])), _mm_mul_ps(y, _mm_set1_ps(band[1]))),
                                         _mm_mul_ps(z, _mm_set1_ps(band[2]))),
                              _mm_set1_ps(band[3]));
  __m128 in = _mm_and_ps(_mm_cmpgt_ps(h, _mm_set1_ps(band[4])), _mm_cmple_ps(h, _mm_set1_ps(band[5])));
  in = _mm_and_ps(in, _mm_and_ps(_mm_cmpge_ps(x, _mm_set1_ps(lo[0])), _mm_cmple_ps(x, _mm_set1_ps(hi[0]))));
  in = _mm_and_ps(in, _mm_and_ps(_mm_cmpge_ps(y, _mm_set1_ps(lo[1])), _mm_cmple_ps(y, _mm_set1_ps(hi[1]))));
  in = _mm_and_ps(in, _mm_and_ps(_mm_cmpge_ps(z, _mm_set1_ps(lo[2])), _mm_cmple_ps(z, _mm_set1_ps(hi[2]))));
  return static_cast<unsigned>(_mm_movemask_ps(in));
}
#endif

#if defined(TASKREC_VOXEL_AVX2)
using segmenter_kernels::load8_xyz;

// band_mask() eight points at a time with AVX2: the points' x, y, z transposed as in keys_avx2, then the
// crop and band tests; bit j of mask[k] is point 8k + j. Returns how many points it did, a multiple of 8.
__attribute__((target("avx2"))) std::size_t band_mask_avx2(const float* p, std::size_t count, Vec3 lo,
                                                           Vec3 hi, const float* band, Vec3 base,
                                                           float inv_voxel, std::uint8_t* mask, std::uint64_t* keys,
                                                           std::uint32_t& finite, std::uint32_t& kept) {
  const __m256 b0 = _mm256_set1_ps(base[0]), b1 = _mm256_set1_ps(base[1]), b2 = _mm256_set1_ps(base[2]);
  const __m256 inv = _mm256_set1_ps(inv_voxel), zero = _mm256_setzero_ps();
  const __m256 lo0 = _mm256_set1_ps(lo[0]), lo1 = _mm256_set1_ps(lo[1]), lo2 = _mm256_set1_ps(lo[2]);
  const __m256 hi0 = _mm256_set1_ps(hi[0]), hi1 = _mm256_set1_ps(hi[1]), hi2 = _mm256_set1_ps(hi[2]);
  const __m256 pa = _mm256_set1_ps(band[0]), pb = _mm256_set1_ps(band[1]), pc = _mm256_set1_ps(band[2]);
  const __m256 pd = _mm256_set1_ps(band[3]), h_lo = _mm256_set1_ps(band[4]), h_hi = _mm256_set1_ps(band[5]);
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    __m256 x, y, z;
    load8_xyz(p + 3 * i, x, y, z);
    const __m256 fin = _mm256_and_ps(_mm256_cmp_ps(x, y, _CMP_ORD_Q), _mm256_cmp_ps(z, z, _CMP_ORD_Q));
    // Plane::distance's operations in its order, so the same test as the scalar path.
    const __m256 h = _mm256_add_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, pa), _mm256_mul_ps(y, pb)), _mm256_mul_ps(z, pc)), pd);
    __m256 in = _mm256_and_ps(_mm256_cmp_ps(h, h_lo, _CMP_GT_OQ), _mm256_cmp_ps(h, h_hi, _CMP_LE_OQ));
    finite += static_cast<std::uint32_t>(__builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(fin))));
    mask[i / 8] = 0;
    // Most of a frame (the table, the floor, holes) is outside the band: the crop is tested only for
    // groups with a point in it.
    if (_mm256_movemask_ps(in) == 0) continue;
    in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(x, lo0, _CMP_GE_OQ), _mm256_cmp_ps(x, hi0, _CMP_LE_OQ)));
    in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(y, lo1, _CMP_GE_OQ), _mm256_cmp_ps(y, hi1, _CMP_LE_OQ)));
    in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(z, lo2, _CMP_GE_OQ), _mm256_cmp_ps(z, hi2, _CMP_LE_OQ)));
    const int bits = _mm256_movemask_ps(in);
    kept += static_cast<std::uint32_t>(__builtin_popcount(static_cast<unsigned>(bits)));
    mask[i / 8] = static_cast<std::uint8_t>(bits);
    if (bits == 0) continue;
    // The keys as keys_avx2 computes them (only those of the points kept are read).
    const __m256i ix = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(x, inv), b0), zero));
    const __m256i iy = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(y, inv), b1), zero));
    const __m256i iz = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_sub_ps(_mm256_mul_ps(z, inv), b2), zero));
    const __m256i high = _mm256_or_si256(_mm256_slli_epi32(ix, 2 * kVoxelAxisBits - 32), _mm256_srli_epi32(iy, 32 - kVoxelAxisBits));
    const __m256i low = _mm256_or_si256(_mm256_slli_epi32(iy, kVoxelAxisBits), iz);
    const __m256i k0145 = _mm256_unpacklo_epi32(low, high), k2367 = _mm256_unpackhi_epi32(low, high);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + i), _mm256_permute2x128_si256(k0145, k2367, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + i + 4), _mm256_permute2x128_si256(k0145, k2367, 0x31));
  }
  return i;
}
#endif

}  // namespace

std::uint32_t Segmenter::band_mask(const float* p, std::size_t count, const float* band, std::uint8_t* mask,
                                   std::uint64_t* keys, std::uint32_t& finite) const {
  const Vec3 lo = config_.crop_min;
  const Vec3 hi = config_.crop_max;
  std::uint32_t kept = 0;
  std::size_t i = 0;
#if defined(TASKREC_VOXEL_AVX2)
  if (avx2_) i = band_mask_avx2(p, count, lo, hi, band, base_, inv_voxel_, mask, keys, finite, kept);
#endif
  const auto key_of = [&](const float* q) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a) {  // voxel_of()'s arithmetic: the same voxel as the other paths
      const float t = q[a] * inv_voxel_ - base_[a];
      c[a] = t > 0.0f ? static_cast<std::uint32_t>(t) : 0u;
    }
    return voxel_key(c[0], c[1], c[2]);
  };
#if defined(__SSE2__)
  for (; i + 8 <= count; i += 8) {  // four points at a time, the keys of the kept ones one by one
    unsigned fin_lo = 0, fin_hi = 0;
    const unsigned bits = band_bits4(p + 3 * i, lo, hi, band, fin_lo) | band_bits4(p + 3 * i + 12, lo, hi, band, fin_hi) << 4;
    finite += static_cast<std::uint32_t>(__builtin_popcount(fin_lo | fin_hi << 4));
    kept += static_cast<std::uint32_t>(__builtin_popcount(bits));
    mask[i / 8] = static_cast<std::uint8_t>(bits);
    for (unsigned b = bits; b; b &= b - 1) {
      const std::size_t j = static_cast<std::size_t>(__builtin_ctz(b));
      keys[i + j] = key_of(p + 3 * (i + j));
    }
  }
#endif
  for (; i < count; i += 8) {  // eight points (the last byte: those that remain) at a time
    unsigned bits = 0;
    for (std::size_t j = 0; j < 8 && i + j < count; ++j) {
      const float* q = p + 3 * (i + j);
      if (!(q[0] == q[0] && q[1] == q[1] && q[2] == q[2])) continue;
      ++finite;
      const float h = band[0] * q[0] + band[1] * q[1] + band[2] * q[2] + band[3];
      if (!(h > band[4] && h <= band[5])) continue;
      if (!(in_range(q[0], lo[0], hi[0]) && in_range(q[1], lo[1], hi[1]) && in_range(q[2], lo[2], hi[2]))) continue;
      bits |= 1u << j;
      ++kept;
      keys[i + j] = key_of(q);
    }
    mask[i / 8] = static_cast<std::uint8_t>(bits);
  }
  return kept;
}

Status Segmenter::segment_organized(const float* xyz, std::size_t width, std::size_t height, bool track) {
  const Status p = organized_plane(xyz, width, height, track);
  if (p == Status::kInvalidArgument) return p;
  const Status v = voxelize_above(xyz, width, height);
  const Status c = cluster();
  if (p != Status::kOk) return p;
  return v != Status::kOk ? v : c;
}

Status Segmenter::voxelize_above(const float* xyz, std::size_t width, std::size_t height) {
  edge_count_ = 0;
  edges_valid_ = false;
  if (config_status_ != Status::kOk) return config_status_;
  if (!plane_.found) return Status::kOk;  // no table, no objects on it: nothing to voxelize
  if (xyz == nullptr && width * height > 0) return Status::kInvalidArgument;
  // The band: a point farther than the plane distance minus the margin above the plane (and not beyond
  // the highest object plus the margin) can lie in a voxel whose centroid is above the plane distance.
  const float band[6] = {plane_.a, plane_.b, plane_.c, plane_.d, config_.plane_distance_m - band_margin_,
                         config_.max_height_m + band_margin_};
  // Image adjacency: each row as the voxel of each of its pixels (kNoVoxel where none), and the pairs of
  // different voxels of 4-neighbouring pixels (the pixel to the left, the pixel above) listed as edges for
  // cluster() by row_edges(), a vector pass over the row and the row above.
  const bool adjacency = height > 1 && width <= capacity::kMaxImageWidth;
  std::uint32_t* above = row_voxel_.data() + kRowPad;
  std::uint32_t* here = above + kRowStride;
  std::uint64_t* above_key = row_key_.data() + kRowPad;  // the keys of those voxels
  std::uint64_t* here_key = above_key + kRowStride;
  bool above_kept = false;  // the row above has kept pixels (else `above` is stale)
  std::uint64_t busy[kRowGroupWords];  // the row's groups of eight pixels with a kept pixel
  bool edges_full = !adjacency;
  const auto edge = [&](std::uint32_t a, std::uint32_t b) {
    if (edge_count_ == capacity::kMaxImageEdges) {
      edges_full = true;
      return;
    }
    edges_[edge_count_++] = Edge{a, b};
  };

  // The frame's voxels go into the small hash (a few thousand voxels above a table fit its 128 KB, most
  // lookups hit the cache), or, when they do not fit, into the large one in a second pass.
  const SegmentationCounts entry = counts_;
  std::uint32_t n = 0;
  std::uint8_t* mask = band_mask_.data();
  std::uint64_t* key = chunk_key_.data();
  const float* const end = xyz + 3 * width * height;
  const auto pass = [&](auto& hash, bool last) {
    if constexpr (std::is_same_v<decltype(hash), CompactVoxelHash&>) {
      hash.clear(key_.data());
      active_small_ = &hash;
    } else {
      hash.clear();
      active_ = &hash;
      active_small_ = nullptr;
    }
    counts_ = entry;
    n = 0;
    edge_count_ = 0;
    edges_full = !adjacency;
    above_kept = false;
    std::uint64_t last_key = kNoKey;  // the voxel of the last run (the next run of the row may share it)
    std::uint32_t last_id = kNoVoxel;
    for (std::size_t v = 0; v < height; ++v) {
      const float* row = xyz + 3 * v * width;
      bool here_kept = false;
      for (std::size_t u0 = 0; u0 < width; u0 += capacity::kVoxelChunk) {
        // One bit per pixel of the chunk, eight pixels a byte: finite, inside the crop and the band.
        const std::size_t len = std::min(capacity::kVoxelChunk, width - u0);
        const std::uint32_t in_band = band_mask(row + 3 * u0, len, band, mask, key, counts_.input_points);
        counts_.cropped_points += in_band;
        if (in_band == 0) continue;
        if (adjacency && !here_kept) {  // the row's first kept pixels
          fill_row(here, width, kNoVoxel);
          std::fill(busy, busy + kRowGroupWords, 0);
        }
        here_kept = true;
        if (adjacency) mark_busy(mask, (len + 7) / 8, u0 / 8, busy);
        // The chunk's runs of consecutive kept pixels in one voxel, as bit sets of their first and last
        // pixels: each run's points then go into their voxel together, one lookup a run.
        std::uint64_t first[kChunkWords], last_px[kChunkWords];
        const std::size_t words = run_bounds(mask, key, len, first, last_px);
        BitCursor starts{first, words}, ends{last_px, words};
        for (std::size_t a = 0, b = 0; starts.next(a) && ends.next(b);) {
          const std::uint64_t k = key[a];
          const auto ua = static_cast<std::uint32_t>(u0 + a), ub = static_cast<std::uint32_t>(u0 + b);
          // The run's voxel: the last run's, or the voxel of the pixel above its first or its last pixel
          // (a voxel seen in the row above is found without a hash lookup), else the hash's.
          std::uint32_t id = kNoVoxel;
          if (k == last_key) {
            id = last_id;
          } else if (above_kept) {
            const std::uint32_t p = above[ua], q = above[ub];
            if (p != kNoVoxel && above_key[ua] == k) {
              id = p;
            } else if (q != kNoVoxel && above_key[ub] == k) {
              id = q;
            }
          }
          if (id == kNoVoxel) {
            bool inserted = false;
            id = n < max_voxels_ ? hash.find_or_insert(k, n, inserted) : hash.find(k);
            if (id == VoxelHash::kMissing) {
              if (!last) return false;  // the small hash is full: again with the large one
              counts_.dropped_points += ub - ua + 1;  // the grid is full: the points are dropped
              last_key = kNoKey;
              continue;
            }
            if (inserted) {
              std::memset(&sum_[4 * id], 0, 4 * sizeof(float));
              members_[id] = 0;
              key_[id] = k;
              ++n;
            }
          }
          last_key = k, last_id = id;
          add_run(&sum_[4 * id], row + 3 * ua, ub - ua + 1, end);
          members_[id] += ub - ua + 1;
          if (adjacency) mark_run(here, here_key, ua, ub, id, k);
        }
      }
      if (!adjacency) continue;
      if (here_kept) row_edges(here, above, above_kept, busy, avx2_, edge);
      std::swap(above, here);
      std::swap(above_key, here_key);
      above_kept = here_kept;
    }
    return true;
  };
  if (!pass(small_voxels_, false)) pass(voxels_, true);
  for (std::uint32_t i = 0; i < n; ++i) {
    const float inv = 1.0f / static_cast<float>(members_[i]);
    for (int a = 0; a < 3; ++a) centroid_[3 * i + a] = sum_[4 * i + a] * inv;
  }
  counts_.downsampled_points = n;
  counts_.image_edges = static_cast<std::uint32_t>(edge_count_);
  edges_valid_ = !edges_full;
  if (!edges_valid_) edge_count_ = 0;
  return counts_.dropped_points ? Status::kCapacityExceeded : Status::kOk;
}

std::uint32_t Segmenter::mask_above(const float* xyz, std::size_t count, float min_height, std::uint8_t* mask,
                                    std::uint64_t* keys) const {
  const float band[6] = {plane_.a, plane_.b, plane_.c, plane_.d, min_height, std::numeric_limits<float>::infinity()};
  std::uint32_t finite = 0;
  return band_mask(xyz, std::min(count, capacity::kVoxelChunk), band, mask, keys, finite);
}

void Segmenter::join_image_neighbours() {
  // In batches: first the pairs of object voxels within the tolerance, without a branch (a pair is
  // written always and kept by advancing the count), then their unions. Most pairs are decided by the
  // first step, whose branches were mispredicted a third of the time.
  constexpr std::size_t kBatch = 512;
  Edge batch[kBatch];
  const float tol2 = config_.tolerance_m * config_.tolerance_m;
  for (std::size_t e = 0; e < edge_count_;) {
    std::size_t count = 0;
    for (const std::size_t stop = std::min(edge_count_, e + kBatch); e < stop; ++e) {
      const std::uint32_t a = object_of_[edges_[e].a], b = object_of_[edges_[e].b];
      const float* p = &centroid_[3 * edges_[e].a];
      const float* q = &centroid_[3 * edges_[e].b];
      const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      batch[count] = Edge{a, b};
      // Not on the plane, not too high, and near enough.
      count += static_cast<std::size_t>((a != kNoVoxel) & (b != kNoVoxel) & (dx * dx + dy * dy + dz * dz <= tol2));
    }
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t ra = find_root(batch[i].a), rb = find_root(batch[i].b);
      if (ra == rb) continue;
      if (ra < rb) {  // the smaller index is the root
        parent_[rb] = ra;
      } else {
        parent_[ra] = rb;
      }
    }
  }
}

}  // namespace taskrec::objects

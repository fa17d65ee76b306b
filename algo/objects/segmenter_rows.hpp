// The organised voxel pass's rows of pixel voxels (segmenter_organized.cpp): each kept pixel's voxel in
// its row, and the pairs of different voxels of 4-neighbouring pixels found from two such rows, eight
// pixels at a time (AVX2 chosen at run time, else one by one). Internal to algo/objects.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "algo/capacity.hpp"
#include "algo/objects/segmenter_kernels.hpp"

namespace taskrec::objects::segmenter_rows {

using segmenter_kernels::kRowPad;

// A row of pixel voxels (kNoVoxel where no pixel is kept) with kRowPad entries before it that are always
// kNoVoxel: the pixel left of the first is no pixel.
inline constexpr std::uint32_t kNoPixelVoxel = 0xffffffffu;

// The row's first `width` entries and the padding after them set to `value`.
inline void fill_row(std::uint32_t* row, std::size_t width, std::uint32_t value) {
  std::fill(row, row + width + kRowPad, value);
}

// The pixels ua..ub of a row given voxel `id` and its key. With SSE2, four at a time: the voxels past ub
// that these stores overwrite are set back to kNoPixelVoxel by a store of four more, which the later runs
// of the row (to the right) overwrite in turn; so every entry left of the next run is right. A key is
// read only where the voxel is not kNoPixelVoxel.
inline void mark_run(std::uint32_t* row, std::uint64_t* row_key, std::uint32_t ua, std::uint32_t ub, std::uint32_t id,
                     std::uint64_t key) {
#if defined(__SSE2__)
  const __m128i v = _mm_set1_epi32(static_cast<int>(id));
  const __m128i k = _mm_set1_epi64x(static_cast<long long>(key));
  std::uint32_t x = ua;
  do {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row + x), v);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row_key + x), k);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row_key + x + 2), k);
    x += 4;
  } while (x <= ub);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(row + ub + 1), _mm_set1_epi32(-1));
#else
  std::fill(row + ua, row + ub + 1, id);
  std::fill(row_key + ua, row_key + ub + 1, key);
#endif
}

// Words of one bit per group of eight pixels of a row.
inline constexpr std::size_t kRowGroupWords = (capacity::kMaxImageWidth / 8 + 63) / 64;

// Bit g of busy[] for each group g of the `groups` groups of eight pixels at `mask` (a chunk's band mask,
// kVoxelChunk / 8 bytes) with a kept pixel, the chunk's groups counted from `first_group` (a multiple of
// 16: chunks start at multiples of kVoxelChunk pixels). With SSE2, sixteen groups at a time.
inline void mark_busy(const std::uint8_t* mask, std::size_t groups, std::size_t first_group, std::uint64_t* busy) {
  static_assert(capacity::kVoxelChunk % 128 == 0, "a chunk's groups start at a multiple of 16");
#if defined(__SSE2__)
  for (std::size_t g = 0; g < groups; g += 16) {
    const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(mask + g));
    std::uint64_t bits = ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, _mm_setzero_si128()))) & 0xffffu;
    if (groups - g < 16) bits &= (std::uint64_t{1} << (groups - g)) - 1;
    busy[(first_group + g) / 64] |= bits << ((first_group + g) % 64);
  }
#else
  for (std::size_t g = 0; g < groups; ++g)
    busy[(first_group + g) / 64] |= std::uint64_t{mask[g] != 0} << ((first_group + g) % 64);
#endif
}

// The pairs of different voxels of 4-neighbouring pixels in the group of eight pixels from column u of a
// row `here` (each pixel with the pixel to its left, and with the pixel above when `above_kept`), given
// to `edge` once per stretch: a pair that the pixel to the left has with the pixel above it, or that the
// pixel above has with its left neighbour, is the same pair again and is not given.
template <typename EdgeFn>
void group_edges_scalar(const std::uint32_t* here, const std::uint32_t* above, bool above_kept, std::size_t u,
                        EdgeFn& edge) {
  for (std::size_t j = u; j < u + 8; ++j) {
    const std::uint32_t cur = here[j], left = here[j - 1];
    if (cur == kNoPixelVoxel) continue;
    const std::uint32_t up = above_kept ? above[j] : kNoPixelVoxel;
    const std::uint32_t up_left = above_kept ? above[j - 1] : kNoPixelVoxel;
    if (up != kNoPixelVoxel && up != cur && left != up && !(left == cur && up_left == up)) edge(up, cur);
    if (left != kNoPixelVoxel && left != cur && !(up == cur && up_left == left)) edge(left, cur);
  }
}

// The lanes' pairs given to `edge`: bit j of up_bits (left_bits) for pixel u + j's pair with the pixel
// above (to its left).
template <typename EdgeFn>
inline void give_pairs(const std::uint32_t* here, const std::uint32_t* above, std::size_t u, unsigned up_bits,
                       unsigned left_bits, EdgeFn& edge) {
  for (; up_bits; up_bits &= up_bits - 1) {
    const std::size_t j = u + static_cast<std::size_t>(__builtin_ctz(up_bits));
    edge(above[j], here[j]);
  }
  for (; left_bits; left_bits &= left_bits - 1) {
    const std::size_t j = u + static_cast<std::size_t>(__builtin_ctz(left_bits));
    edge(here[j - 1], here[j]);
  }
}

#if defined(TASKREC_VOXEL_AVX2)
// group_edges_scalar() for the eight pixels at once: the same tests lane by lane.
__attribute__((target("avx2"))) inline void group_bits_avx2(const std::uint32_t* here, const std::uint32_t* above,
                                                           bool above_kept, std::size_t u, unsigned& up_bits,
                                                           unsigned& left_bits) {
  const __m256i none = _mm256_set1_epi32(-1);
  const __m256i cur = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(here + u));
  const __m256i left = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(here + u - 1));
  const __m256i up = above_kept ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(above + u)) : none;
  const __m256i up_left = above_kept ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(above + u - 1)) : none;
  const __m256i cur_none = _mm256_cmpeq_epi32(cur, none);
  const __m256i same_left = _mm256_cmpeq_epi32(cur, left), same_up = _mm256_cmpeq_epi32(cur, up);
  const __m256i skip_up = _mm256_or_si256(_mm256_or_si256(cur_none, _mm256_cmpeq_epi32(up, none)),
                                          _mm256_or_si256(_mm256_or_si256(same_up, _mm256_cmpeq_epi32(left, up)),
                                                          _mm256_and_si256(same_left, _mm256_cmpeq_epi32(up, up_left))));
  const __m256i skip_left = _mm256_or_si256(_mm256_or_si256(cur_none, _mm256_cmpeq_epi32(left, none)),
                                            _mm256_or_si256(same_left, _mm256_and_si256(same_up, _mm256_cmpeq_epi32(left, up_left))));
  up_bits = ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(skip_up))) & 0xffu;
  left_bits = ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(skip_left))) & 0xffu;
}
#endif

// The pairs of a row: group_edges_scalar() over the groups of eight pixels marked in `busy` (the others
// have no kept pixel, so no pair), eight at a time with AVX2.
template <typename EdgeFn>
void row_edges(const std::uint32_t* here, const std::uint32_t* above, bool above_kept, const std::uint64_t* busy,
               bool avx2, EdgeFn& edge) {
  for (std::size_t w = 0; w < kRowGroupWords; ++w)
    for (std::uint64_t bits = busy[w]; bits; bits &= bits - 1) {
      const std::size_t u = 8 * (64 * w + static_cast<std::size_t>(__builtin_ctzll(bits)));
#if defined(TASKREC_VOXEL_AVX2)
      if (avx2) {
        unsigned up_bits = 0, left_bits = 0;
        group_bits_avx2(here, above, above_kept, u, up_bits, left_bits);
        give_pairs(here, above, u, up_bits, left_bits, edge);
        continue;
      }
#else
      (void)avx2;
#endif
      group_edges_scalar(here, above, above_kept, u, edge);
    }
}

}  // namespace taskrec::objects::segmenter_rows

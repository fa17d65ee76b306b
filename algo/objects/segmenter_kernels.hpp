// Kernels shared by the segmenter's unorganised (segmenter.cpp) and organised (segmenter_organized.cpp)
// paths: the range test, PCL's voxel index, the run sums and the SSE2 / AVX2 transposes of points.
// Internal to algo/objects.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace taskrec::objects::segmenter_kernels {

// voxelize_above()'s rows of pixel voxels: each row of at most kMaxImageWidth pixels with kRowPad entries
// before and after it (the vector stores of a row's last run reach into the padding after it).
inline constexpr std::size_t kRowPad = 8;
inline constexpr std::size_t kRowStride = capacity::kMaxImageWidth + 2 * kRowPad;

inline bool in_range(float v, float lo, float hi) { return v >= lo && v <= hi; }  // false for NaN

// Voxel index of a coordinate along one axis, PCL's convention: floor(v / voxel) over absolute space, so
// voxel faces lie on multiples of the voxel size whatever the crop.
inline std::int64_t voxel_index(float v, float inv_voxel) { return static_cast<std::int64_t>(std::floor(v * inv_voxel)); }

// The running sums x, y, z of the voxel that the current run of points falls in, in one SSE register (the
// fourth lane is not used): one addition per point, lane by lane the same float additions as three scalar
// ones, so the same sums. Without SSE, four floats.
struct RunSum {
#if defined(__SSE2__)
  __m128 s = _mm_setzero_ps();
  void zero() { s = _mm_setzero_ps(); }
  void load(const float* m) { s = _mm_loadu_ps(m); }
  void store(float* m) const { _mm_storeu_ps(m, s); }
  // `p` is a point of a cloud ending at `end`: its x, y, z and the next float, unless that is past the end.
  void add(const float* p, const float* end) {
    s = _mm_add_ps(s, p + 4 <= end ? _mm_loadu_ps(p) : _mm_setr_ps(p[0], p[1], p[2], 0.0f));
  }
#else
  float s[4] = {0, 0, 0, 0};
  void zero() { s[0] = s[1] = s[2] = s[3] = 0.0f; }
  void load(const float* m) { s[0] = m[0], s[1] = m[1], s[2] = m[2], s[3] = m[3]; }
  void store(float* m) const { m[0] = s[0], m[1] = s[1], m[2] = s[2], m[3] = s[3]; }
  void add(const float* p, const float*) { s[0] += p[0], s[1] += p[1], s[2] += p[2]; }
#endif
};

#if defined(__SSE2__)
// Four points (12 floats at q: x0y0z0x1 y1z1x2y2 z2x3y3z3) as x, y and z vectors.
inline void load4_xyz(const float* q, __m128& x, __m128& y, __m128& z) {
  const __m128 a = _mm_loadu_ps(q), b = _mm_loadu_ps(q + 4), c = _mm_loadu_ps(q + 8);
  const __m128 x2y2x3y3 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));
  const __m128 y0z0y1z1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
  x = _mm_shuffle_ps(a, x2y2x3y3, _MM_SHUFFLE(2, 0, 3, 0));
  y = _mm_shuffle_ps(y0z0y1z1, x2y2x3y3, _MM_SHUFFLE(3, 1, 2, 0));
  z = _mm_shuffle_ps(y0z0y1z1, c, _MM_SHUFFLE(3, 0, 3, 1));
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#define TASKREC_VOXEL_AVX2 1
// Eight points (24 floats at q) as x, y and z vectors: each half of four points transposed as in the SSE2
// path, then the halves joined.
__attribute__((target("avx2"))) inline void load8_xyz(const float* q, __m256& x, __m256& y, __m256& z) {
  __m128 xs[2], ys[2], zs[2];
  for (int h = 0; h < 2; ++h) {
    const __m128 a = _mm_loadu_ps(q + 12 * h), b = _mm_loadu_ps(q + 12 * h + 4), c = _mm_loadu_ps(q + 12 * h + 8);
    const __m128 x2y2x3y3 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));
    const __m128 y0z0y1z1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
    xs[h] = _mm_shuffle_ps(a, x2y2x3y3, _MM_SHUFFLE(2, 0, 3, 0));
    ys[h] = _mm_shuffle_ps(y0z0y1z1, x2y2x3y3, _MM_SHUFFLE(3, 1, 2, 0));
    zs[h] = _mm_shuffle_ps(y0z0y1z1, c, _MM_SHUFFLE(3, 0, 3, 1));
  }
  x = _mm256_set_m128(xs[1], xs[0]), y = _mm256_set_m128(ys[1], ys[0]), z = _mm256_set_m128(zs[1], zs[0]);
}
#endif

}  // namespace taskrec::objects::segmenter_kernels

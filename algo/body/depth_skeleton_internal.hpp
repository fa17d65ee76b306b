#pragma once
// What depth_skeleton.cpp and depth_skeleton_track.cpp share (private to algo/body).
#include <limits>

namespace taskrec::body::detail {

inline constexpr float kInf = std::numeric_limits<float>::infinity();
// A frame with fewer valid nodes than this share of the grid has no usable depth (1 %: a blank frame, a
// frame of dropouts); a person at 4 m still covers about 3 % of the image.
inline constexpr float kMinValidShare = 0.01f;

// a and b: three floats each (a pointer into a cloud or a Vec3).
template <class A, class B>
inline float dist2(const A& a, const B& b) {
  const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace taskrec::body::detail

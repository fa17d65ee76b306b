#pragma once
// The one 3-D point and vector type of taskrec (algo/ and hal/ alike): metres, single precision, in
// whichever frame the caller states (the camera's: x right, y down, z forward; the simulator's world).
#include <cmath>

namespace taskrec {

struct Vec3 {
  float x = 0, y = 0, z = 0;
  Vec3 operator+(Vec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(Vec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  float operator[](int k) const { return k == 0 ? x : k == 1 ? y : z; }
  float& operator[](int k) { return k == 0 ? x : k == 1 ? y : z; }
  static Vec3 from(const float* p) { return {p[0], p[1], p[2]}; }
};
inline float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline float norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(Vec3 a) {
  const float n = norm(a);
  return n > 0 ? a * (1.0f / n) : Vec3{0, 0, 1};
}
// |a - b|, summed in the order x, y, z.
inline float distance(Vec3 a, Vec3 b) {
  const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace taskrec

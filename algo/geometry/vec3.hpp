#pragma once
// The one 3-D point and vector type of taskrec (algo/ and hal/ alike): metres, in whichever frame the caller
// states (the camera's: x right, y down, z forward; the simulator's world). `Vec3` is single precision, the
// perception pipeline's; `Vec3d` is double, the gesture features' (actions::Point3). Every sum runs in the
// order x, y, z, so the two precisions compute the same expressions.
#include <cmath>

namespace taskrec {

template <class T>
struct BasicVec3 {
  T x = 0, y = 0, z = 0;
  BasicVec3 operator+(BasicVec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  BasicVec3 operator-(BasicVec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  BasicVec3 operator*(T s) const { return {x * s, y * s, z * s}; }
  T operator[](int k) const { return k == 0 ? x : k == 1 ? y : z; }
  T& operator[](int k) { return k == 0 ? x : k == 1 ? y : z; }
  static BasicVec3 from(const T* p) { return {p[0], p[1], p[2]}; }
};
using Vec3 = BasicVec3<float>;
using Vec3d = BasicVec3<double>;

template <class T>
inline T dot(BasicVec3<T> a, BasicVec3<T> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
inline BasicVec3<T> cross(BasicVec3<T> a, BasicVec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
inline T norm(BasicVec3<T> a) {
  return std::sqrt(dot(a, a));
}
template <class T>
inline BasicVec3<T> normalized(BasicVec3<T> a) {
  const T n = norm(a);
  return n > 0 ? a * (T(1) / n) : BasicVec3<T>{0, 0, 1};
}
// |a - b|, summed in the order x, y, z.
template <class T>
inline T distance(BasicVec3<T> a, BasicVec3<T> b) {
  const T dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace taskrec

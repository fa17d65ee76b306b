#pragma once
// A camera's pose in the kitchen frame (x to the table camera's right, y away from it, z up; metres) and the
// rigid transform between two cameras' frames. The colour camera's frame: x right, y down, z forward.
#include <cmath>

#include "algo/geometry/vec3.hpp"

namespace taskrec::hal {

struct CameraPose {
  Vec3 position;
  float yaw_rad = 0;    // about z from +y (0: looking along +y)
  float pitch_rad = 0;  // down
};

// The camera's axes in the world for a yaw about z and a pitch down: x right, y down, z forward.
// p_camera = (dot(p - camera, x), dot(p - camera, y), dot(p - camera, z)).
inline void camera_axes(float yaw, float pitch, Vec3& x, Vec3& y, Vec3& z) {
  const float c = std::cos(pitch), s = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
  x = {cy, -sy, 0};
  z = {sy * c, cy * c, -s};
  y = cross(z, x);
}

// p_to = R p_from + t.
struct RigidTransform {
  float r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 t;
  Vec3 apply(Vec3 p) const {
    return {r[0] * p.x + r[1] * p.y + r[2] * p.z + t.x, r[3] * p.x + r[4] * p.y + r[5] * p.z + t.y,
            r[6] * p.x + r[7] * p.y + r[8] * p.z + t.z};
  }
};

// From `from`'s camera frame to `to`'s, both poses in one frame: p_world = A_f^T p_from + c_f,
// p_to = A_t (p_world - c_t), A a camera's axes as rows, c its position.
inline RigidTransform table_from(const CameraPose& to, const CameraPose& from) {
  Vec3 ta[3], fa[3];
  camera_axes(to.yaw_rad, to.pitch_rad, ta[0], ta[1], ta[2]);
  camera_axes(from.yaw_rad, from.pitch_rad, fa[0], fa[1], fa[2]);
  const Vec3 d = from.position - to.position;
  RigidTransform out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.r[3 * i + j] = dot(ta[i], fa[j]);
    out.t[i] = dot(ta[i], d);
  }
  return out;
}

}  // namespace taskrec::hal

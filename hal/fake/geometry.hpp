#pragma once
// The simulator's shapes and their ray intersections. Rays are o + t d with d scaled so that t is the depth
// along the camera's optical axis (what a Kinect measures), so a hit's t is its depth directly.
#include <cmath>
#include <cstdint>

#include "algo/geometry/vec3.hpp"

namespace taskrec::hal::sim {

// The project's one Vec3 (algo/geometry/vec3.hpp) and its operations.
using taskrec::Vec3;
using taskrec::cross;
using taskrec::dot;
using taskrec::norm;
using taskrec::normalized;

// A rotation as its three axes (columns): world = ax * local.x + ay * local.y + az * local.z.
struct Frame3 {
  Vec3 ax{1, 0, 0}, ay{0, 1, 0}, az{0, 0, 1};
  Vec3 to_local(Vec3 v) const { return {dot(v, ax), dot(v, ay), dot(v, az)}; }
  Vec3 to_world(Vec3 v) const { return ax * v.x + ay * v.y + az * v.z; }
};
// A rotation by `angle` (radians) about the world Y axis (the pour tilt), then about Z by `yaw`.
Frame3 rotation_yz(float tilt_about_y, float yaw_about_z);

enum class ShapeKind : std::uint8_t { kBox, kEllipsoid, kCylinder, kCapsule };

struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Vec3 centre;            // kCapsule: end a
  Vec3 end;               // kCapsule: end b
  Vec3 half{0.1f, 0.1f, 0.1f};  // box half sizes, ellipsoid radii, cylinder (r, r, half height); capsule x = r
  Frame3 axes;
  std::uint8_t rgb[3] = {200, 200, 200};
  float bound_radius() const;
  Vec3 bound_centre() const { return kind == ShapeKind::kCapsule ? (centre + end) * 0.5f : centre; }
};

// The nearest hit in (0, t_max): returns true with t and the outward normal.
bool intersect(const Shape& s, Vec3 o, Vec3 d, float t_max, float& t, Vec3& normal);

}  // namespace taskrec::hal::sim

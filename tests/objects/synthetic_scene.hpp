#pragma once
// Synthetic clouds with known answers for the objects tests: a plane of given normal and offset sampled on
// a regular grid, and solid boxes standing off it along the normal.
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

namespace taskrec::test {

struct Scene {
  std::vector<float> xyz;
  void add(const Eigen::Vector3d& p) {
    xyz.push_back(static_cast<float>(p.x()));
    xyz.push_back(static_cast<float>(p.y()));
    xyz.push_back(static_cast<float>(p.z()));
  }
  std::size_t size() const { return xyz.size() / 3; }
};

// A frame on the plane n.p + d = 0 (n unit, d > 0 puts the camera on n's side): `origin` the point of the
// plane nearest to (0, 0, 1) m, u and v spanning the plane.
struct PlaneFrame {
  Eigen::Vector3d n, origin, u, v;
  PlaneFrame(const Eigen::Vector3d& normal, double d) {
    n = normal.normalized();
    const Eigen::Vector3d ahead(0, 0, 1);
    origin = ahead - (n.dot(ahead) + d) * n;
    u = n.cross(Eigen::Vector3d::UnitZ()).normalized();
    v = n.cross(u).normalized();
  }
};

// The plane's square of side `side` around its origin, every `step` metres.
inline void add_plane(Scene& s, const PlaneFrame& f, double side, double step) {
  for (double a = -side / 2; a <= side / 2; a += step)
    for (double b = -side / 2; b <= side / 2; b += step) s.add(f.origin + a * f.u + b * f.v);
}

// A solid box of edges (eu, ev, en) whose bottom face is `lift` above the plane, centred at (cu, cv) in
// the plane's coordinates, filled every `step` metres. Returns the box centre.
inline Eigen::Vector3d add_box(Scene& s, const PlaneFrame& f, double cu, double cv, double eu, double ev, double en,
                               double lift, double step) {
  const Eigen::Vector3d base = f.origin + cu * f.u + cv * f.v + lift * f.n;
  for (double a = -eu / 2; a <= eu / 2 + 1e-9; a += step)
    for (double b = -ev / 2; b <= ev / 2 + 1e-9; b += step)
      for (double h = 0; h <= en + 1e-9; h += step) s.add(base + a * f.u + b * f.v + h * f.n);
  return base + (en / 2) * f.n;
}

}  // namespace taskrec::test

#pragma once
// Local surface geometry of the descriptor's voxels, in closed form (no iteration over a neighbourhood's
// sorted values, no trigonometry):
//   smallest_eigenvector: the normal of a neighbourhood, the eigenvector of the smallest eigenvalue of
//     its 3 x 3 covariance;
//   CurvatureFit: the shape operator of the surface at a voxel from its neighbours, S d ~ the change of
//     normal over an offset d in the tangent plane, fitted by least squares; its eigenvalues are the
//     principal curvatures (1 / radius), what RSD estimates from the same pairs of neighbours.
#include "algo/geometry/vec3.hpp"

namespace taskrec::objects {

// The unit eigenvector of the smallest eigenvalue of the symmetric positive semi-definite matrix
// [c[0] c[1] c[2]; c[1] c[3] c[4]; c[2] c[4] c[5]], as the dominant eigenvector of its adjugate (whose
// columns are cross products of C's rows) by kNormalIterations steps of power iteration from the
// adjugate's largest column: the direction error shrinks as (l0 / l1)^(kNormalIterations + 1), below
// 1e-4 rad once l0 <= l1 / 5 (a surface patch); where l0 and l1 are close (an edge, a corner, noise) the
// direction is ill-defined and only approximated. A matrix of rank below 2 (zero, a line) gives (0, 0, 1).
inline constexpr int kNormalIterations = 4;
Vec3 smallest_eigenvector(const float c[6]);

// Two unit vectors that complete the unit vector n to a right-handed orthonormal basis (e1, e2, n).
void tangent_basis(const Vec3& n, Vec3& e1, Vec3& e2);

// Least-squares shape operator at a point with unit normal n: add() each neighbour's offset d from the
// point and its unit normal m (either sign), then principal() gives the absolute principal curvatures.
class CurvatureFit {
 public:
  explicit CurvatureFit(const Vec3& n) : n_(n) { tangent_basis(n, e1_, e2_); }
  void add(const Vec3& d, const Vec3& m) {
    // The neighbour's normal turned to this side (normals from a covariance have no sign), then its
    // change from n in the tangent plane: n itself has no tangent component.
    const float sign = dot(m, n_) < 0 ? -1.0f : 1.0f;
    const float x = dot(d, e1_), y = dot(d, e2_);
    const float gx = sign * dot(m, e1_), gy = sign * dot(m, e2_);
    a00_ += x * x, a01_ += x * y, a11_ += y * y;
    b00_ += gx * x, b01_ += gx * y, b10_ += gy * x, b11_ += gy * y;
  }
  // |k| largest and smallest, 1/m. false when the offsets do not span the tangent plane (fewer than two
  // neighbours off one line).
  bool principal(float& k_max, float& k_min) const;

 private:
  Vec3 n_, e1_, e2_;
  // Sums of x x^T (xx, xy, yy) and of g x^T (g the normal's change in the tangent plane), x the offset
  // in the tangent plane.
  float a00_ = 0, a01_ = 0, a11_ = 0;
  float b00_ = 0, b01_ = 0, b10_ = 0, b11_ = 0;
};

}  // namespace taskrec::objects

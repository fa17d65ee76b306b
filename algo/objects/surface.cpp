#include "algo/objects/surface.hpp"

#include <cmath>

namespace taskrec::objects {

Vec3 smallest_eigenvector(const float c[6]) {
  // Scaled by the trace, so that the products below stay near 1 in float.
  const float t = c[0] + c[3] + c[5];
  if (!(t > 0)) return {0, 0, 1};
  const float k = 1.0f / t;
  const float a00 = c[0] * k, a01 = c[1] * k, a02 = c[2] * k, a11 = c[3] * k, a12 = c[4] * k, a22 = c[5] * k;
  // adj(A) = det(A) A^-1 has the eigenvalues l1 l2 >= l0 l2 >= l0 l1 on the same eigenvectors: the
  // smallest eigenvector of A is its dominant one. Its columns are the cross products of A's rows.
  const float j00 = a11 * a22 - a12 * a12, j01 = a02 * a12 - a01 * a22, j02 = a01 * a12 - a02 * a11;
  const float j11 = a00 * a22 - a02 * a02, j12 = a01 * a02 - a00 * a12, j22 = a00 * a11 - a01 * a01;
  const float n0 = j00 * j00 + j01 * j01 + j02 * j02, n1 = j01 * j01 + j11 * j11 + j12 * j12;
  const float n2 = j02 * j02 + j12 * j12 + j22 * j22;
  Vec3 x = n0 >= n1 && n0 >= n2 ? Vec3{j00, j01, j02} : (n1 >= n2 ? Vec3{j01, j11, j12} : Vec3{j02, j12, j22});
  // Power iteration: each step shrinks the other components by l0 / l1 relative to the dominant one.
  // Rescaled every second step only: each step multiplies the length by at most l1 l2 <= 1/4.
  for (int i = 0; i < kNormalIterations; ++i) {
    x = Vec3{j00 * x.x + j01 * x.y + j02 * x.z, j01 * x.x + j11 * x.y + j12 * x.z, j02 * x.x + j12 * x.y + j22 * x.z};
    if (i % 2 == 0) continue;
    const float m = std::fabs(x.x) + std::fabs(x.y) + std::fabs(x.z);
    if (!(m > 1e-30f)) return {0, 0, 1};
    x = x * (1.0f / m);
  }
  return normalized(x);
}

void tangent_basis(const Vec3& n, Vec3& e1, Vec3& e2) {
  // Crossed with the coordinate axis least aligned with n, the best conditioned choice.
  const float ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  const Vec3 axis = ax <= ay && ax <= az ? Vec3{1, 0, 0} : (ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  e1 = normalized(cross(n, axis));
  e2 = cross(n, e1);
}

bool CurvatureFit::principal(float& k_max, float& k_min) const {
  // S = B A^-1 (B = sum g x^T, A = sum x x^T), made symmetric (a shape operator is), then its two
  // eigenvalues in closed form.
  const float det = a00_ * a11_ - a01_ * a01_;
  const float trace = a00_ + a11_;
  if (!(det > 1e-4f * trace * trace)) return false;  // the offsets (nearly) on one line
  const float inv = 1.0f / det;
  const float s00 = (b00_ * a11_ - b01_ * a01_) * inv, s01 = (b01_ * a00_ - b00_ * a01_) * inv;
  const float s10 = (b10_ * a11_ - b11_ * a01_) * inv, s11 = (b11_ * a00_ - b10_ * a01_) * inv;
  const float mean = 0.5f * (s00 + s11), half = 0.5f * (s00 - s11), off = 0.5f * (s01 + s10);
  const float g = std::sqrt(half * half + off * off);
  const float k1 = std::fabs(mean + g), k2 = std::fabs(mean - g);
  k_max = k1 > k2 ? k1 : k2;
  k_min = k1 > k2 ? k2 : k1;
  return true;
}

}  // namespace taskrec::objects

// The descriptor's local surface geometry against independent truths: Eigen's eigen solver for the
// normals' 3 x 3 problem, the exact normals and curvatures of a plane, a sphere and a cylinder.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "algo/objects/descriptor.hpp"
#include "algo/objects/surface.hpp"

using namespace taskrec;

namespace {

constexpr double kPi = 3.14159265358979;

float median(std::vector<float> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST_CASE("surface: the smallest eigenvector matches Eigen's solver on random covariances") {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    // A random rotation and eigenvalues with a clear smallest one (a surface patch: thin along one axis).
    const Eigen::Matrix3d q = Eigen::Quaterniond(u(gen), u(gen), u(gen), u(gen)).normalized().toRotationMatrix();
    const double big = 1e-4 * (1 + u(gen)), mid = big * (0.3 + 0.3 * (1 + u(gen))), small = mid * 0.2 * (1 + u(gen));
    const Eigen::Matrix3d c = q * Eigen::Vector3d(small, mid, big).asDiagonal() * q.transpose();
    const float packed[6] = {static_cast<float>(c(0, 0)), static_cast<float>(c(0, 1)), static_cast<float>(c(0, 2)),
                             static_cast<float>(c(1, 1)), static_cast<float>(c(1, 2)), static_cast<float>(c(2, 2))};
    const Vec3 n = objects::smallest_eigenvector(packed);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(c);
    const Eigen::Vector3d truth = e.eigenvectors().col(0);
    CAPTURE(trial);
    CHECK(std::fabs(norm(n) - 1.0f) < 1e-5f);
    CHECK(std::fabs(n.x * truth.x() + n.y * truth.y() + n.z * truth.z()) > 0.9999);
  }
  const float zero[6] = {0, 0, 0, 0, 0, 0}, line[6] = {1, 0, 0, 0, 0, 0};
  CHECK(objects::smallest_eigenvector(zero).z == 1.0f);
  CHECK(norm(objects::smallest_eigenvector(line)) == doctest::Approx(1.0f));
}

TEST_CASE("surface: the shape operator fit gives 1/R on a sphere and 1/R, 0 on a cylinder") {
  // Exact points and normals around a point of the surface, offsets up to 1.5 cm.
  for (double r : {0.02, 0.05, 0.2}) {
    const Vec3 n{0, 0, 1};
    objects::CurvatureFit sphere(n), cylinder(n);
    for (int i = 0; i < 12; ++i) {
      const double a = 2 * kPi * i / 12, t = 0.005 + 0.01 * (i % 2);
      // Sphere centred at (0, 0, -r): the point (0, 0, 0) and its neighbours at polar angle t / r.
      const double th = t / r;
      const Vec3 m{static_cast<float>(std::sin(th) * std::cos(a)), static_cast<float>(std::sin(th) * std::sin(a)),
                   static_cast<float>(std::cos(th))};
      sphere.add(Vec3{m.x * static_cast<float>(r), m.y * static_cast<float>(r), static_cast<float>(r * std::cos(th) - r)},
                 m * (i % 3 == 0 ? -1.0f : 1.0f));  // either sign of the neighbour's normal
      // Cylinder of axis y through (0, 0, -r): the normal turns with x only.
      const double x = t * std::cos(a), y = t * std::sin(a), phi = x / r;
      const Vec3 mc{static_cast<float>(std::sin(phi)), 0, static_cast<float>(std::cos(phi))};
      cylinder.add(Vec3{static_cast<float>(r * std::sin(phi)), static_cast<float>(y), static_cast<float>(r * std::cos(phi) - r)}, mc);
    }
    float kmax = 0, kmin = 0;
    CAPTURE(r);
    REQUIRE(sphere.principal(kmax, kmin));
    CHECK(kmax == doctest::Approx(1 / r).epsilon(0.02));
    CHECK(kmin == doctest::Approx(1 / r).epsilon(0.02));
    REQUIRE(cylinder.principal(kmax, kmin));
    CHECK(kmax == doctest::Approx(1 / r).epsilon(0.02));
    CHECK(kmin < 0.02 / r);
  }
  objects::CurvatureFit on_a_line(Vec3{0, 0, 1});  // offsets along one line: no tangent plane
  for (int i = 1; i < 5; ++i) on_a_line.add(Vec3{0.01f * static_cast<float>(i), 0, 0}, Vec3{0, 0, 1});
  float a = 0, b = 0;
  CHECK_FALSE(on_a_line.principal(a, b));
}

TEST_CASE("surface: a tilted plane's voxels get its normal, a ball and a tube their curvatures") {
  auto d = std::make_unique<objects::Descriptor>();
  std::vector<float> f(objects::kDescriptorLength);
  // A plane through (0.02, -0.1, 1.1) with normal (1, 2, 3) / |.|, sampled every 2 mm over 16 x 16 cm.
  const Eigen::Vector3d normal = Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Vector3d e1 = normal.cross(Eigen::Vector3d::UnitX()).normalized(), e2 = normal.cross(e1);
  std::vector<float> xyz;
  for (double a = -0.08; a <= 0.08; a += 0.002)
    for (double b = -0.08; b <= 0.08; b += 0.002) {
      const Eigen::Vector3d p = Eigen::Vector3d(0.02, -0.1, 1.1) + a * e1 + b * e2;
      for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(p[k]));
    }
  REQUIRE(d->compute(xyz.data(), nullptr, xyz.size() / 3, f.data()) == Status::kOk);
  // The voxels are in the cluster's principal-axes frame: there the plane's normal is the third axis.
  std::size_t with_normal = 0;
  for (std::size_t v = 0; v < d->voxel_count(); ++v) {
    const float* n = d->voxel_normal(v);
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
    ++with_normal;
    CHECK(std::fabs(n[2]) > 0.999f);
    CHECK(d->curvature_max(v) < 1.0f);
  }
  CHECK(with_normal > d->voxel_count() * 9 / 10);
  // A ball of radius 5 cm and a tube of radius 4 cm, every 2 mm: the voxels' median curvatures.
  for (const double r : {0.05, 0.04}) {
    std::vector<float> pts;
    const bool ball = r == 0.05;
    if (ball) {
      for (int i = 0; i <= 80; ++i) {
        const double th = kPi * i / 80;
        const int around = std::max(1, static_cast<int>(2 * kPi * r * std::sin(th) / 0.002));
        for (int j = 0; j < around; ++j)
          for (double c : {std::sin(th) * std::cos(2 * kPi * j / around), std::sin(th) * std::sin(2 * kPi * j / around), std::cos(th)})
            pts.push_back(static_cast<float>(r * c + 1.0));
      }
    } else {
      for (int i = 0; i < 126; ++i)
        for (double z = -0.15; z <= 0.15; z += 0.002)
          for (double c : {r * std::cos(2 * kPi * i / 126), r * std::sin(2 * kPi * i / 126), 1.0 + z}) pts.push_back(static_cast<float>(c));
    }
    REQUIRE(d->compute(pts.data(), nullptr, pts.size() / 3, f.data()) == Status::kOk);
    std::vector<float> kmax, kmin;
    for (std::size_t v = 0; v < d->voxel_count(); ++v)
      if (d->curvature_max(v) > 0) kmax.push_back(d->curvature_max(v)), kmin.push_back(d->curvature_min(v));
    CAPTURE(r);
    REQUIRE(kmax.size() > d->voxel_count() / 2);
    CHECK(median(kmax) == doctest::Approx(1 / r).epsilon(0.2));
    if (ball) CHECK(median(kmin) == doctest::Approx(1 / r).epsilon(0.2));
    else CHECK(median(kmin) < 0.2 / r);
  }
}

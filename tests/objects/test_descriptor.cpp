// The VOSCH-style descriptor: a hand-computed two-voxel case, histograms that sum to one, surface types
// of known shapes, and invariance to rotations of the cloud.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "algo/objects/descriptor.hpp"

using namespace taskrec;
using objects::kDescriptorLength;

namespace {

struct Cloud {
  std::vector<float> xyz;
  std::vector<std::uint8_t> rgb;
  void add(const Eigen::Vector3d& p, std::array<std::uint8_t, 3> c) {
    for (int a = 0; a < 3; ++a) xyz.push_back(static_cast<float>(p[a]));
    rgb.insert(rgb.end(), c.begin(), c.end());
  }
  std::size_t size() const { return xyz.size() / 3; }
  Cloud rotated(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) const {
    Cloud out;
    for (std::size_t i = 0; i < size(); ++i) {
      const Eigen::Vector3d p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      out.add(r * p + t, {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]});
    }
    return out;
  }
};

constexpr double kPi = 3.14159265358979;

// An upright cylinder of radius r and height h centred at c, its side white and its top red, sampled
// every `step` metres (a dense scan of the whole surface).
Cloud cylinder(double r, double h, const Eigen::Vector3d& c, double step) {
  Cloud s;
  const int around = static_cast<int>(2 * kPi * r / step);
  for (int i = 0; i < around; ++i) {
    const double a = 2 * kPi * i / around;
    for (double z = -h / 2; z <= h / 2; z += step) s.add(c + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z), {236, 234, 228});
  }
  for (double x = -r; x <= r; x += step)
    for (double y = -r; y <= r; y += step)
      if (x * x + y * y < r * r) s.add(c + Eigen::Vector3d(x, y, h / 2), {186, 32, 38});
  return s;
}

// The surface of a box of half sizes (hx, hy, hz), blue, every `step` metres.
Cloud box(double hx, double hy, double hz, const Eigen::Vector3d& c, double step) {
  Cloud s;
  const double h[3] = {hx, hy, hz};
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (double a = -h[u]; a <= h[u] + 1e-9; a += step)
        for (double b = -h[v]; b <= h[v] + 1e-9; b += step) {
          Eigen::Vector3d p;
          p[axis] = sign * h[axis];
          p[u] = a;
          p[v] = b;
          s.add(c + p, {58, 92, 204});
        }
    }
  return s;
}

Cloud sphere(double r, const Eigen::Vector3d& c, double step) {
  Cloud s;
  const int rings = static_cast<int>(kPi * r / step);
  for (int i = 0; i <= rings; ++i) {
    const double th = kPi * i / rings;
    const int around = std::max(1, static_cast<int>(2 * kPi * r * std::sin(th) / step));
    for (int j = 0; j < around; ++j) {
      const double ph = 2 * kPi * j / around;
      s.add(c + r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)), {188, 196, 72});
    }
  }
  return s;
}

std::vector<float> describe(objects::Descriptor& d, const Cloud& c) {
  std::vector<float> out(kDescriptorLength, -1.0f);
  REQUIRE(d.compute(c.xyz.data(), c.rgb.data(), c.size(), out.data()) == Status::kOk);
  return out;
}

double l1(const std::vector<float>& a, const std::vector<float>& b, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t k = from; k < to; ++k) s += std::fabs(a[k] - b[k]);
  return s;
}

double sum(const std::vector<float>& a, std::size_t from, std::size_t n) {
  double s = 0;
  for (std::size_t k = from; k < from + n; ++k) s += a[k];
  return s;
}

// The most common surface type among the voxels that are not noise.
objects::SurfaceType dominant_type(const objects::Descriptor& d) {
  int count[objects::kSurfaceTypes] = {};
  for (std::size_t v = 0; v < d.voxel_count(); ++v) ++count[static_cast<int>(d.type_of(v))];
  int best = 1;
  for (int t = 1; t < 5; ++t)
    if (count[t] > count[best]) best = t;
  return static_cast<objects::SurfaceType>(best);
}

}  // namespace

TEST_CASE("descriptor: two adjacent voxels, one red and one blue, computed by hand") {
  auto d = std::make_unique<objects::Descriptor>();
  Cloud c;
  // Two points 1 cm apart: in the principal-axes frame at -0.5 cm and +0.5 cm on the first axis, the
  // centroids of two neighbouring voxels.
  c.add({0.005, 0.005, 0.505}, {255, 0, 0});
  c.add({0.015, 0.005, 0.505}, {0, 0, 255});
  const std::vector<float> f = describe(*d, c);
  REQUIRE(d->voxel_count() == 2);
  // Each voxel has one neighbour: fewer than min_neighbours (5), so both are noise.
  CHECK(d->type_of(0) == objects::SurfaceType::kNoise);
  CHECK(d->type_of(1) == objects::SurfaceType::kNoise);
  // Transitions: 1 occupied pair (noise, noise) and 2 x 25 empty neighbours (empty, noise): 51 in all.
  const std::size_t noise = static_cast<std::size_t>(objects::SurfaceType::kNoise);
  CHECK(f[objects::kShapeOffset + objects::pair_bin(noise, noise, objects::kSurfaceTypes) - 1] == doctest::Approx(1.0 / 51));
  CHECK(f[objects::kShapeOffset + objects::pair_bin(0, noise, objects::kSurfaceTypes) - 1] == doctest::Approx(50.0 / 51));
  // Colours: pure red is hue 0 (bin 0), pure blue hue 240 (bin 8); each half of the voxels; one pair.
  CHECK(f[objects::kColourOffset + 0] == doctest::Approx(0.5));
  CHECK(f[objects::kColourOffset + 8] == doctest::Approx(0.5));
  CHECK(f[objects::kColourPairOffset + objects::pair_bin(0, 8, objects::kColours)] == doctest::Approx(1.0));
  CHECK(sum(f, objects::kColourPairOffset, objects::kColourPairBins) == doctest::Approx(1.0));
  // Size: the two points 1 cm apart: standard deviation 0.5 cm and extent 1 cm along the main axis, none
  // across; sqrt(2 voxels) x 1 cm.
  CHECK(f[objects::kSizeOffset + 0] == doctest::Approx(0.005).epsilon(1e-4));
  CHECK(f[objects::kSizeOffset + 1] == doctest::Approx(0.0).epsilon(1e-4));
  CHECK(f[objects::kSizeOffset + 3] == doctest::Approx(0.01).epsilon(1e-4));
  CHECK(f[objects::kSizeOffset + 4] == doctest::Approx(0.0).epsilon(1e-4));
  CHECK(f[objects::kSizeOffset + 6] == doctest::Approx(std::sqrt(2.0) * 0.01).epsilon(1e-4));
}

TEST_CASE("descriptor: soft colour weights sum to one and follow hue, saturation and shading") {
  const float grey[3] = {150, 152, 162}, dim_grey[3] = {45, 46, 49}, red[3] = {186, 32, 38}, dim_red[3] = {56, 10, 11};
  float w[objects::kColours], v[objects::kColours];
  for (const float* c : {grey, dim_grey, red, dim_red}) {
    objects::Descriptor::colour_weights(c, w);
    double s = 0;
    for (float x : w) s += x;
    CHECK(s == doctest::Approx(1.0));
  }
  objects::Descriptor::colour_weights(red, w);
  objects::Descriptor::colour_weights(dim_red, v);  // the same red at 30 % light: the same hue bins
  CHECK(w[0] + w[11] + w[1] == doctest::Approx(1.0));
  CHECK(v[0] + v[11] + v[1] == doctest::Approx(1.0));
  objects::Descriptor::colour_weights(grey, w);  // saturation 0.07: grey, no hue
  CHECK(w[objects::kDarkColour] + w[objects::kLightColour] == doctest::Approx(1.0));
}

TEST_CASE("descriptor: fixed length, histograms summing to one, for clouds of every size") {
  auto d = std::make_unique<objects::Descriptor>();
  for (const Cloud& c : {cylinder(0.04, 0.095, {0, 0, 1}, 0.003), box(0.11, 0.0125, 0.008, {0.1, 0, 1.2}, 0.003),
                         sphere(0.08, {0, 0.2, 1.5}, 0.003)}) {
    std::vector<float> f(kDescriptorLength + 1, -7.0f);  // one guard value past the end
    REQUIRE(d->compute(c.xyz.data(), c.rgb.data(), c.size(), f.data()) == Status::kOk);
    CHECK(f[kDescriptorLength] == -7.0f);
    for (std::size_t k = 0; k < kDescriptorLength; ++k) CHECK(f[k] >= 0.0f);
    CHECK(sum(f, objects::kShapeOffset, objects::kShapeBins) == doctest::Approx(1.0));
    CHECK(sum(f, objects::kColourOffset, objects::kColours) == doctest::Approx(1.0));
    CHECK(sum(f, objects::kColourPairOffset, objects::kColourPairBins) == doctest::Approx(1.0).epsilon(1e-4));
  }
}

TEST_CASE("descriptor: a plane, a sphere and a cylinder get their surface types") {
  auto d = std::make_unique<objects::Descriptor>();
  std::vector<float> f(kDescriptorLength);
  Cloud plane;
  for (double x = -0.1; x <= 0.1; x += 0.003)
    for (double y = -0.1; y <= 0.1; y += 0.003) plane.add({x, y, 1.0}, {200, 200, 200});
  REQUIRE(d->compute(plane.xyz.data(), plane.rgb.data(), plane.size(), f.data()) == Status::kOk);
  CHECK(dominant_type(*d) == objects::SurfaceType::kPlane);
  const Cloud ball = sphere(0.04, {0, 0, 1}, 0.002);
  REQUIRE(d->compute(ball.xyz.data(), ball.rgb.data(), ball.size(), f.data()) == Status::kOk);
  CHECK(dominant_type(*d) == objects::SurfaceType::kSphere);
  Cloud tube;  // a long cylinder's side only, radius 4 cm
  for (int i = 0; i < 126; ++i)
    for (double z = -0.15; z <= 0.15; z += 0.002)
      tube.add({0.04 * std::cos(2 * kPi * i / 126), 0.04 * std::sin(2 * kPi * i / 126), 1.0 + z}, {200, 200, 200});
  REQUIRE(d->compute(tube.xyz.data(), tube.rgb.data(), tube.size(), f.data()) == Status::kOk);
  CHECK(dominant_type(*d) == objects::SurfaceType::kCylinder);
}

TEST_CASE("descriptor: rotating the cloud about the vertical or any axis leaves it nearly unchanged") {
  auto d = std::make_unique<objects::Descriptor>();
  const Cloud cup = cylinder(0.04, 0.095, Eigen::Vector3d(0, 0, 0), 0.002);
  const Cloud sugar = box(0.055, 0.035, 0.085, Eigen::Vector3d(0, 0, 0), 0.002);
  const Eigen::Vector3d at(0.013, -0.27, 1.31);  // off the voxel grid's faces
  const std::vector<float> cup0 = describe(*d, cup.rotated(Eigen::Matrix3d::Identity(), at));
  const std::vector<float> sugar0 = describe(*d, sugar.rotated(Eigen::Matrix3d::Identity(), at));
  const double between_shape = l1(cup0, sugar0, objects::kShapeOffset, objects::kShapeBins);
  const double between_colour = l1(cup0, sugar0, objects::kColourOffset, objects::kSizeOffset);
  REQUIRE(between_shape > 0.2);
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 2, 3).normalized(),
                                  Eigen::Vector3d(-0.3, 1, 0.2).normalized()};
  for (const Eigen::Vector3d& axis : axes) {
    for (double angle : {0.3, 1.1, 2.5, 4.0}) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      for (const auto& [cloud, ref] : {std::pair{&cup, &cup0}, std::pair{&sugar, &sugar0}}) {
        const std::vector<float> f = describe(*d, cloud->rotated(r, at));
        CAPTURE(angle);
        CAPTURE(axis.transpose());
        // Shape histogram: rotated copies differ by under a third of what separates the cup from the box.
        CHECK(l1(f, *ref, objects::kShapeOffset, objects::kShapeBins) < between_shape / 3);
        CHECK(l1(f, *ref, objects::kColourOffset, objects::kSizeOffset) < between_colour / 10);
        // Size cues within 1 cm and 15 % of the area.
        for (std::size_t k = 0; k < 6; ++k) CHECK(std::fabs(f[objects::kSizeOffset + k] - (*ref)[objects::kSizeOffset + k]) < 0.01);
        CHECK(std::fabs(f[objects::kSizeOffset + 6] / (*ref)[objects::kSizeOffset + 6] - 1) < 0.075);
      }
    }
  }
}

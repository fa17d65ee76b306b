// The segmentation on synthetic scenes with known answers: plane coefficients, cluster counts and
// centroids, the tolerance, the minimum size, empty frames, capacities and bad settings; the organised
// path against a pixel-by-pixel brute force.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "algo/objects/depth_to_points.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "tests/objects/synthetic_scene.hpp"

using namespace taskrec;
using namespace taskrec::objects;
using taskrec::test::PlaneFrame;
using taskrec::test::Scene;

namespace {


double centroid_distance(const Cluster& c, const Eigen::Vector3d& p) {
  return (Eigen::Vector3d(c.centroid[0], c.centroid[1], c.centroid[2]) - p).norm();
}

}  // namespace

TEST_CASE("a tilted table with two boxes: the plane's coefficients, two clusters at the boxes' centres") {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.1, -1.0, -0.4).normalized();
  const PlaneFrame f(normal, 0.8);
  Scene s;
  add_plane(s, f, 1.0, 0.004);
  const Eigen::Vector3d a = add_box(s, f, -0.2, 0.1, 0.08, 0.10, 0.12, 0.015, 0.004);
  const Eigen::Vector3d b = add_box(s, f, 0.2, -0.1, 0.10, 0.06, 0.20, 0.015, 0.004);
  Segmenter seg(SegmenterConfig{});
  REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
  const Plane& p = seg.plane();
  REQUIRE(p.found);
  CHECK(p.d > 0);  // the camera on the positive side
  CHECK(std::abs(p.a - normal.x()) < 1e-4);
  CHECK(std::abs(p.b - normal.y()) < 1e-4);
  CHECK(std::abs(p.c - normal.z()) < 1e-4);
  CHECK(std::abs(p.d - 0.8) < 1e-4);
  REQUIRE(seg.cluster_count() == 2);
  // Largest first: box b (10 x 6 x 20 cm) has more voxels than a (8 x 10 x 12 cm).
  CHECK(seg.cluster_at(0).points > seg.cluster_at(1).points);
  CHECK(centroid_distance(seg.cluster_at(0), b) < 0.005);
  CHECK(centroid_distance(seg.cluster_at(1), a) < 0.005);
  CHECK(seg.counts().input_points == s.size());
  // Every downsampled point labelled with a cluster lies in that cluster's bounds.
  std::size_t labelled = 0, outside = 0;
  for (std::size_t i = 0; i < seg.counts().downsampled_points; ++i) {
    const std::int32_t k = seg.cluster_of(i);
    if (k < 0) continue;
    ++labelled;
    const Cluster& c = seg.cluster_at(static_cast<std::size_t>(k));
    for (std::size_t ax = 0; ax < 3; ++ax) {
      const float x = seg.downsampled()[3 * i + ax];
      outside += x < c.min[ax] || x > c.max[ax];
    }
  }
  CHECK(outside == 0);
  CHECK(labelled == seg.cluster_at(0).points + seg.cluster_at(1).points);
}

TEST_CASE("the same frame gives the same plane and clusters, bit for bit, in two segmenters") {
  const PlaneFrame f(Eigen::Vector3d(0, -1, -0.2), 0.7);
  Scene s;
  add_plane(s, f, 0.8, 0.005);
  add_box(s, f, 0.0, 0.0, 0.1, 0.1, 0.1, 0.0, 0.005);
  Segmenter one(SegmenterConfig{}), two(SegmenterConfig{});
  REQUIRE(one.segment(s.xyz.data(), s.size()) == Status::kOk);
  REQUIRE(two.segment(s.xyz.data(), s.size()) == Status::kOk);
  REQUIRE(one.segment(s.xyz.data(), s.size()) == Status::kOk);  // a second frame in the same segmenter
  CHECK(one.plane().a == two.plane().a);
  CHECK(one.plane().b == two.plane().b);
  CHECK(one.plane().c == two.plane().c);
  CHECK(one.plane().d == two.plane().d);
  REQUIRE(one.cluster_count() == 1);
  REQUIRE(two.cluster_count() == 1);
  CHECK(one.cluster_at(0).points == two.cluster_at(0).points);
  CHECK(one.cluster_at(0).centroid[2] == two.cluster_at(0).centroid[2]);
}

TEST_CASE("a box standing on the table: the part above the plane band is its cluster") {
  const PlaneFrame f(Eigen::Vector3d(0, -1, 0), 0.5);
  Scene s;
  add_plane(s, f, 1.0, 0.004);
  add_box(s, f, 0.1, 0.1, 0.1, 0.1, 0.15, 0.0, 0.004);
  Segmenter seg(SegmenterConfig{});
  REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
  REQUIRE(seg.cluster_count() == 1);
  const Cluster& c = seg.cluster_at(0);
  // Heights above the plane are 1 - 15 cm: the band of 1 cm stays with the table.
  CHECK(c.min[1] > 0.5f - 0.151f);
  CHECK(c.max[1] < 0.5f - 0.009f);
  CHECK(std::abs(c.centroid[1] - (0.5 - 0.08)) < 0.006);
}

TEST_CASE("the tolerance decides: boxes 1.5 cm apart are one cluster, 3.5 cm apart two") {
  for (const double gap : {0.015, 0.035}) {
    const PlaneFrame f(Eigen::Vector3d(0, -1, 0), 0.6);
    Scene s;
    add_plane(s, f, 1.0, 0.005);
    const double w = 0.08;
    add_box(s, f, -(w + gap) / 2, 0.0, w, w, w, 0.02, 0.004);
    add_box(s, f, (w + gap) / 2, 0.0, w, w, w, 0.02, 0.004);
    Segmenter seg(SegmenterConfig{});
    REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
    CHECK(seg.cluster_count() == (gap < 0.02 ? 1u : 2u));
  }
}

TEST_CASE("clusters below the minimum size are dropped and counted") {
  const PlaneFrame f(Eigen::Vector3d(0, -1, 0), 0.6);
  Scene s;
  add_plane(s, f, 1.0, 0.005);
  add_box(s, f, 0.2, 0.0, 0.1, 0.1, 0.1, 0.02, 0.004);    // 10 x 10 x 10 voxels: kept
  add_box(s, f, -0.2, 0.0, 0.03, 0.03, 0.03, 0.02, 0.004);  // about 3 x 3 x 3 voxels: dropped
  SegmenterConfig c;
  c.min_cluster_points = 100;
  Segmenter seg(c);
  REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
  CHECK(seg.cluster_count() == 1);
  CHECK(seg.counts().small_clusters == 1);
  c.min_cluster_points = 10;
  Segmenter keep_all(c);
  REQUIRE(keep_all.segment(s.xyz.data(), s.size()) == Status::kOk);
  CHECK(keep_all.cluster_count() == 2);
}

TEST_CASE("frames without a plane or without objects give an empty result, not a fault") {
  Segmenter seg(SegmenterConfig{});
  // Nothing at all.
  CHECK(seg.segment(nullptr, 0) == Status::kOk);
  CHECK_FALSE(seg.plane().found);
  CHECK(seg.cluster_count() == 0);
  // Only holes (an organised cloud with no reading).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> holes(3 * 100, nan);
  CHECK(seg.segment(holes.data(), 100) == Status::kOk);
  CHECK(seg.counts().input_points == 0);
  CHECK(seg.cluster_count() == 0);
  // A few scattered points: too few for a table.
  Scene sparse;
  for (int k = 0; k < 200; ++k) sparse.add(Eigen::Vector3d(0.01 * (k % 17), 0.013 * (k % 11), 1.0 + 0.007 * k));
  CHECK(seg.segment(sparse.xyz.data(), sparse.size()) == Status::kOk);
  CHECK_FALSE(seg.plane().found);
  CHECK(seg.cluster_count() == 0);
  // A bare table.
  Scene bare;
  add_plane(bare, PlaneFrame(Eigen::Vector3d(0, -1, 0), 0.6), 1.0, 0.005);
  CHECK(seg.segment(bare.xyz.data(), bare.size()) == Status::kOk);
  CHECK(seg.plane().found);
  CHECK(seg.cluster_count() == 0);
  CHECK(seg.counts().object_voxels == 0);
}

TEST_CASE("the workspace crop: a box outside it is not seen") {
  const PlaneFrame f(Eigen::Vector3d(0, -1, 0), 0.6);
  Scene s;
  add_plane(s, f, 1.0, 0.005);
  add_box(s, f, 0.3, 0.0, 0.1, 0.1, 0.1, 0.02, 0.004);
  add_box(s, f, -0.3, 0.0, 0.1, 0.1, 0.1, 0.02, 0.004);
  SegmenterConfig c;
  c.crop_min[0] = -0.1f;  // keeps x >= -0.1: the box at x = -0.3 is outside
  Segmenter seg(c);
  REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
  CHECK(seg.counts().cropped_points < seg.counts().input_points);
  REQUIRE(seg.cluster_count() == 1);
  CHECK(seg.cluster_at(0).centroid[0] > 0.2f);
}

TEST_CASE("more voxels than kMaxVoxels: the rest are dropped and counted, nothing is overrun") {
  Scene s;  // a 70 x 70 x 70 lattice at 1 cm: 343,000 voxels
  for (int i = 0; i < 70; ++i)
    for (int j = 0; j < 70; ++j)
      for (int k = 0; k < 70; ++k) s.add(Eigen::Vector3d(0.005 + 0.01 * i, 0.005 + 0.01 * j, 1.005 + 0.01 * k));
  Segmenter seg(SegmenterConfig{});
  CHECK(seg.segment(s.xyz.data(), s.size()) == Status::kCapacityExceeded);
  CHECK(seg.counts().downsampled_points == capacity::kMaxVoxels);
  CHECK(seg.counts().dropped_points == s.size() - capacity::kMaxVoxels);
}

TEST_CASE("a segmenter sized for fewer voxels drops and counts the rest, and a recogniser sized so refuses more") {
  Scene s;  // a 10 x 10 x 10 lattice at 1 cm, one point per voxel: 1,000 voxels
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) s.add(Eigen::Vector3d(0.005 + 0.01 * i, 0.005 + 0.01 * j, 1.005 + 0.01 * k));
  SegmenterConfig c;
  c.max_voxels = 256;
  Segmenter small(c);
  CHECK(small.voxelize(s.xyz.data(), s.size()) == Status::kCapacityExceeded);
  CHECK(small.counts().downsampled_points == 256);
  CHECK(small.counts().dropped_points == 1000 - 256);
  Segmenter whole(SegmenterConfig{});
  CHECK(whole.voxelize(s.xyz.data(), s.size()) == Status::kOk);
  CHECK(whole.counts().downsampled_points == 1000);
  ObjectRecognizer sized(256);
  CHECK(sized.gather(s.xyz.data(), nullptr, s.size(), whole) == Status::kCapacityExceeded);
  const Vec3 centre = sized.centre(0, 0);  // no clusters after the refusal
  CHECK(centre.x == 0.0f);
  ObjectRecognizer enough(1000);
  CHECK(enough.gather(s.xyz.data(), nullptr, s.size(), whole) == Status::kOk);
  c.max_voxels = 63;
  CHECK(Segmenter::validate(c) == Status::kInvalidArgument);
  c.max_voxels = static_cast<std::uint32_t>(capacity::kMaxVoxels + 1);
  CHECK(Segmenter::validate(c) == Status::kInvalidArgument);
}

TEST_CASE("settings out of range are refused") {
  SegmenterConfig c;
  CHECK(Segmenter::validate(c) == Status::kOk);
  c.voxel_m = 0.0f;
  CHECK(Segmenter::validate(c) == Status::kInvalidArgument);
  c = SegmenterConfig{};
  c.tolerance_m = 0.05f;  // 5 voxels of 1 cm
  CHECK(Segmenter::validate(c) == Status::kInvalidArgument);
  c = SegmenterConfig{};
  c.ransac_iterations = static_cast<std::uint32_t>(capacity::kMaxRansacIterations + 1);
  CHECK(Segmenter::validate(c) == Status::kInvalidArgument);
  c = SegmenterConfig{};
  c.crop_max[2] = c.crop_min[2];
  CHECK(Segmenter::validate(c) == Status::kInvalidArgument);
  Segmenter bad(c);
  const float p[3] = {0, 0, 1};
  CHECK(bad.segment(p, 1) == Status::kInvalidArgument);
}

TEST_CASE("depth to points: the pinhole model, NaN where there is no reading") {
  const std::uint16_t depth[2 * 3] = {1000, 0, 2000, 500, 1500, 65535};
  float xyz[3 * 6];
  const Intrinsics k{500.0f, 400.0f, 1.0f, 0.5f};
  CHECK(depth_to_points(depth, 3, 2, k, 0.001f, xyz) == 5);
  CHECK(xyz[2] == doctest::Approx(1.0));
  CHECK(xyz[0] == doctest::Approx((0 - 1.0) * 1.0 / 500));
  CHECK(xyz[1] == doctest::Approx((0 - 0.5) * 1.0 / 400));
  CHECK(std::isnan(xyz[3]));
  CHECK(std::isnan(xyz[4]));
  CHECK(std::isnan(xyz[5]));
  CHECK(xyz[3 * 4 + 0] == doctest::Approx(0.0));  // u = 1 = cx
  CHECK(xyz[3 * 4 + 1] == doctest::Approx(0.5 * 1.5 / 400));
  CHECK(xyz[3 * 5 + 2] == doctest::Approx(65.535));
}

TEST_CASE("a box in the corner of the crop: neighbours off the grid are not found, the box is one cluster") {
  const PlaneFrame f(Eigen::Vector3d(0, -1, 0), 0.5);
  Scene s;
  for (double x = 0.0005; x < 1.0; x += 0.005)
    for (double z = 1.0005; z < 2.0; z += 0.005) s.add(Eigen::Vector3d(x, 0.5, z));
  Eigen::Vector3d sum(0, 0, 0);
  std::size_t n = 0;
  for (double x = 0.0005; x < 0.08; x += 0.004)
    for (double y = 0.40; y < 0.48; y += 0.004)
      for (double z = 1.0005; z < 1.08; z += 0.004) {
        s.add(Eigen::Vector3d(x, y, z));
        sum += Eigen::Vector3d(x, y, z);
        ++n;
      }
  SegmenterConfig c;
  c.crop_min[0] = 0.0f;  // the box's voxels have coordinate 0 on x and z
  c.crop_min[2] = 1.0f;
  Segmenter seg(c);
  REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
  REQUIRE(seg.plane().found);
  REQUIRE(seg.cluster_count() == 1);
  CHECK(centroid_distance(seg.cluster_at(0), sum / static_cast<double>(n)) < 0.005);
  CHECK(seg.cluster_at(0).min[0] < 0.005f);
  CHECK(seg.cluster_at(0).min[2] < 1.005f);
}

TEST_CASE("track_plane keeps the table while it fits and fits again when it has moved") {
  const PlaneFrame f(Eigen::Vector3d(0, -1, -0.3), 0.7);
  Scene s;
  add_plane(s, f, 1.0, 0.005);
  add_box(s, f, 0.1, 0.0, 0.1, 0.1, 0.1, 0.0, 0.004);
  Segmenter seg(SegmenterConfig{});
  // First frame: no previous plane, so it is fitted.
  seg.voxelize(s.xyz.data(), s.size());
  REQUIRE(seg.track_plane() == Status::kOk);
  CHECK_FALSE(seg.counts().plane_kept);
  REQUIRE(seg.plane().found);
  const Plane first = seg.plane();
  // The same table again, now with a second box on it: kept, the same coefficients.
  add_box(s, f, -0.2, 0.1, 0.1, 0.1, 0.1, 0.0, 0.004);
  seg.voxelize(s.xyz.data(), s.size());
  REQUIRE(seg.track_plane() == Status::kOk);
  CHECK(seg.counts().plane_kept);
  CHECK(seg.plane().d == first.d);
  REQUIRE(seg.cluster() == Status::kOk);
  CHECK(seg.cluster_count() == 2);
  // The camera moved: the table is 10 cm farther. Fitted again, at the new distance.
  const PlaneFrame g(Eigen::Vector3d(0, -1, -0.3), 0.8);
  Scene t;
  add_plane(t, g, 1.0, 0.005);
  seg.voxelize(t.xyz.data(), t.size());
  REQUIRE(seg.track_plane() == Status::kOk);
  CHECK_FALSE(seg.counts().plane_kept);
  REQUIRE(seg.plane().found);
  CHECK(std::abs(seg.plane().d - 0.8) < 1e-3);
}

namespace {

// A Kinect-like organised frame, 640 x 480 (fx = fy = 525, cx = 319.5, cy = 239.5): a table plane seen
// from above, and fronto-parallel boxes standing on it (an image rectangle whose depth is the box's front
// face where that is nearer than the table). Pixels that see neither are holes (NaN).
struct Box2d {
  int u0, u1, v0, v1;  // image rectangle
  float z;             // depth of its front face, m
};

std::vector<float> organised_frame(const Eigen::Vector3d& normal, double d, const std::vector<Box2d>& boxes) {
  const Eigen::Vector3d n = normal.normalized();
  std::vector<float> xyz(3 * 640 * 480, std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0);
      double z = std::numeric_limits<double>::infinity();
      const double along = n.dot(ray);
      if (along < -1e-6) z = -d / along;  // the table, in front of the camera
      for (const Box2d& b : boxes)
        if (u >= b.u0 && u <= b.u1 && v >= b.v0 && v <= b.v1) z = std::min(z, static_cast<double>(b.z));
      if (!(z < 4.0)) continue;
      float* p = &xyz[3 * (static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u))];
      p[0] = static_cast<float>(ray.x() * z), p[1] = static_cast<float>(ray.y() * z), p[2] = static_cast<float>(z);
    }
  return xyz;
}

}  // namespace

TEST_CASE("an organised frame: the image-space path finds the plane and the clusters of the unorganised one") {
  const Eigen::Vector3d normal(0.0, -1.0, -0.6);
  const std::vector<float> xyz =
      organised_frame(normal, 0.9, {{200, 260, 150, 300, 1.2f}, {380, 450, 180, 320, 1.3f}});
  SegmenterConfig config;
  config.min_cluster_points = 50;
  Segmenter whole(config), organised(config);
  REQUIRE(whole.segment(xyz.data(), 640 * 480) == Status::kOk);
  REQUIRE(organised.segment_organized(xyz.data(), 640, 480) == Status::kOk);
  const Plane& p = organised.plane();
  REQUIRE(p.found);
  const Eigen::Vector3d n = normal.normalized();
  CHECK(std::abs(p.a - n.x()) < 1e-3);
  CHECK(std::abs(p.b - n.y()) < 1e-3);
  CHECK(std::abs(p.c - n.z()) < 1e-3);
  CHECK(std::abs(p.d - 0.9) < 1e-3);
  CHECK(organised.counts().plane_samples > 1000);
  CHECK(organised.counts().plane_samples <= capacity::kMaxPlaneSamples);
  // Only the points above the table are voxelized: far fewer voxels than the whole frame's.
  CHECK(organised.counts().downsampled_points < whole.counts().downsampled_points / 4);
  CHECK(organised.counts().image_edges > 0);
  REQUIRE(whole.cluster_count() == 2);
  REQUIRE(organised.cluster_count() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const Cluster& a = whole.cluster_at(k);
    const Cluster& b = organised.cluster_at(k);
    const Eigen::Vector3d ca(a.centroid[0], a.centroid[1], a.centroid[2]);
    CHECK(centroid_distance(b, ca) < 0.005);
    // The boxes' voxels well above the table are the same voxels: the sizes differ only near the table.
    CHECK(std::abs(static_cast<double>(a.points) - b.points) < 0.05 * a.points);
  }
}

TEST_CASE("an organised frame: surfaces that touch in the image with a depth jump beyond the tolerance are two clusters") {
  // The second box stands right beside the first in the image but 10 cm deeper: one surface in the image,
  // two objects in space.
  const std::vector<float> xyz =
      organised_frame(Eigen::Vector3d(0.0, -1.0, -0.6), 0.9, {{200, 260, 150, 300, 1.2f}, {261, 330, 150, 300, 1.3f}});
  SegmenterConfig config;
  config.min_cluster_points = 50;
  Segmenter seg(config);
  REQUIRE(seg.segment_organized(xyz.data(), 640, 480) == Status::kOk);
  CHECK(seg.cluster_count() == 2);
  // Within the tolerance (1 cm deeper) they are one.
  const std::vector<float> near =
      organised_frame(Eigen::Vector3d(0.0, -1.0, -0.6), 0.9, {{200, 260, 150, 300, 1.2f}, {261, 330, 150, 300, 1.21f}});
  REQUIRE(seg.segment_organized(near.data(), 640, 480) == Status::kOk);
  CHECK(seg.cluster_count() == 1);
  // Two boxes at one depth with two columns of holes between them (5 mm in space, within the tolerance):
  // their pixels do not touch, so they are two clusters.
  std::vector<float> apart =
      organised_frame(Eigen::Vector3d(0.0, -1.0, -0.6), 0.9, {{200, 260, 150, 300, 1.2f}, {263, 330, 150, 300, 1.2f}});
  for (std::size_t v = 0; v < 480; ++v)
    for (std::size_t u = 261; u <= 262; ++u)
      for (int a = 0; a < 3; ++a) apart[3 * (640 * v + u) + static_cast<std::size_t>(a)] = std::numeric_limits<float>::quiet_NaN();
  for (const bool avx2 : {true, false}) {
    seg.set_avx2(avx2);
    REQUIRE(seg.segment_organized(apart.data(), 640, 480) == Status::kOk);
    CHECK(seg.cluster_count() == 2);
  }
}

TEST_CASE("an organised frame with more voxels above the table than the small hash holds: none is dropped") {
  // A wall of 300 x 210 pixels at 1 m in the upper half of the image, above a table 1.5 m below the camera
  // that fills the lower half: at 3 mm voxels the wall alone has about 25,000, more than the 16,384 of the
  // first hash, so the frame is voxelized again with the large one.
  const std::vector<float> xyz = organised_frame(Eigen::Vector3d(0.0, -1.0, -0.2), 1.5, {{150, 450, 20, 230, 1.0f}});
  SegmenterConfig config;
  config.voxel_m = 0.003f;
  config.tolerance_m = 0.006f;
  Segmenter seg(config);
  REQUIRE(seg.organized_plane(xyz.data(), 640, 480) == Status::kOk);
  REQUIRE(seg.plane().found);
  REQUIRE(seg.voxelize_above(xyz.data(), 640, 480) == Status::kOk);
  CHECK(seg.counts().dropped_points == 0);
  CHECK(seg.counts().downsampled_points > capacity::kSmallVoxelHashSlots / 2);
  REQUIRE(seg.cluster() == Status::kOk);
  REQUIRE(seg.cluster_count() >= 1);
  // voxel_of finds a wall point's voxel in the hash that holds them.
  const float* p = &xyz[3 * (120 * 640 + 300)];
  const std::int32_t v = seg.voxel_of(p);
  REQUIRE(v >= 0);
  CHECK(seg.cluster_of(static_cast<std::size_t>(v)) == 0);
}

TEST_CASE("an organised frame: the plane kept from the previous frame while it still fits the pixel sample") {
  const std::vector<float> xyz = organised_frame(Eigen::Vector3d(0.0, -1.0, -0.6), 0.9, {{200, 260, 150, 300, 1.2f}});
  Segmenter seg(SegmenterConfig{});
  REQUIRE(seg.segment_organized(xyz.data(), 640, 480, true) == Status::kOk);
  CHECK_FALSE(seg.counts().plane_kept);  // no previous plane: fitted
  const Plane first = seg.plane();
  REQUIRE(seg.segment_organized(xyz.data(), 640, 480, true) == Status::kOk);
  CHECK(seg.counts().plane_kept);
  CHECK(seg.plane().d == first.d);
  CHECK(seg.cluster_count() == 1);
  // The table moved by 5 cm: fitted again.
  const std::vector<float> moved = organised_frame(Eigen::Vector3d(0.0, -1.0, -0.6), 0.95, {{200, 260, 150, 300, 1.2f}});
  REQUIRE(seg.segment_organized(moved.data(), 640, 480, true) == Status::kOk);
  CHECK_FALSE(seg.counts().plane_kept);
  CHECK(std::abs(seg.plane().d - 0.95) < 1e-3);
}

namespace {

// A noisy organised frame `width` x `height` (fx = fy = 525, principal point at the centre): the table of
// organised_frame, boxes in front of it, every pixel's depth moved by up to +-4 mm (a fixed hash of the
// pixel) and every 29th pixel a hole, so that runs of pixels in one voxel break as in a real frame.
std::vector<float> noisy_frame(int width, int height, const std::vector<Box2d>& boxes) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, -1.0, -0.6).normalized();
  std::vector<float> xyz(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                         std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::uint32_t hash = static_cast<std::uint32_t>(v * width + u) * 2654435761u;
      if ((v * width + u) % 29 == 0) continue;
      const Eigen::Vector3d ray((u - width / 2.0) / 525.0, (v - height / 2.0) / 525.0, 1.0);
      double z = std::numeric_limits<double>::infinity();
      const double along = n.dot(ray);
      if (along < -1e-6) z = -0.9 / along;
      for (const Box2d& b : boxes)
        if (u >= b.u0 && u <= b.u1 && v >= b.v0 && v <= b.v1) z = std::min(z, static_cast<double>(b.z));
      if (!(z < 4.0)) continue;
      z += 0.004 * ((hash >> 8) % 2001 / 1000.0 - 1.0);
      float* p = &xyz[3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u))];
      p[0] = static_cast<float>(ray.x() * z), p[1] = static_cast<float>(ray.y() * z), p[2] = static_cast<float>(z);
    }
  return xyz;
}

// The organised path's result computed the plain way, pixel by pixel, for the plane the segmenter found:
// each pixel inside the crop and the band above the plane into its voxel (sums in pixel order, voxels
// numbered in the order of their first pixel), then union-find over every pair of 4-neighbouring pixels
// whose voxels are both object voxels with centroids within the tolerance.
struct BruteForce {
  std::vector<float> centroids;      // 3 per voxel
  std::vector<std::uint32_t> root;   // per voxel: its component's smallest voxel
  std::vector<std::uint32_t> size;   // per root: its voxels
  std::vector<bool> object;          // per voxel
};

BruteForce brute_force(const std::vector<float>& xyz, int width, int height, const SegmenterConfig& c, const Plane& p) {
  const float inv = 1.0f / c.voxel_m;
  const float lo = c.plane_distance_m - 0.5f * c.voxel_m, hi = c.max_height_m + 0.5f * c.voxel_m;
  std::map<std::uint64_t, std::uint32_t> index;
  std::vector<float> sum;
  std::vector<std::uint32_t> count;
  std::vector<std::int64_t> pixel_voxel(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), -1);
  for (std::size_t i = 0; i < pixel_voxel.size(); ++i) {
    const float* q = &xyz[3 * i];
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && q[a] >= c.crop_min[a] && q[a] <= c.crop_max[a];
    const float h = p.distance(q);
    if (!inside || !(h > lo && h <= hi)) continue;
    std::uint32_t k[3];
    for (int a = 0; a < 3; ++a) {
      const float t = q[a] * inv - static_cast<float>(std::floor(c.crop_min[a] * inv));
      k[a] = t > 0.0f ? static_cast<std::uint32_t>(t) : 0u;
    }
    const auto [it, fresh] = index.emplace(voxel_key(k[0], k[1], k[2]), static_cast<std::uint32_t>(count.size()));
    if (fresh) {
      sum.insert(sum.end(), {0.0f, 0.0f, 0.0f});
      count.push_back(0);
    }
    for (int a = 0; a < 3; ++a) sum[3 * it->second + static_cast<std::size_t>(a)] += q[a];
    ++count[it->second];
    pixel_voxel[i] = it->second;
  }
  BruteForce out;
  const std::size_t n = count.size();
  out.centroids.resize(3 * n);
  out.object.resize(n);
  out.root.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const float f = 1.0f / static_cast<float>(count[v]);
    for (int a = 0; a < 3; ++a) out.centroids[3 * v + static_cast<std::size_t>(a)] = sum[3 * v + static_cast<std::size_t>(a)] * f;
    const float h = p.distance(&out.centroids[3 * v]);
    out.object[v] = h > c.plane_distance_m && h <= c.max_height_m;
    out.root[v] = static_cast<std::uint32_t>(v);
  }
  const auto find = [&](std::uint32_t v) {
    while (out.root[v] != v) v = out.root[v];
    return v;
  };
  const float tol2 = c.tolerance_m * c.tolerance_m;
  const auto join = [&](std::int64_t a, std::int64_t b) {
    if (a < 0 || b < 0 || a == b || !out.object[static_cast<std::size_t>(a)] || !out.object[static_cast<std::size_t>(b)]) return;
    const float* x = &out.centroids[3 * static_cast<std::size_t>(a)];
    const float* y = &out.centroids[3 * static_cast<std::size_t>(b)];
    const float dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
    if (dx * dx + dy * dy + dz * dz > tol2) return;
    const std::uint32_t ra = find(static_cast<std::uint32_t>(a)), rb = find(static_cast<std::uint32_t>(b));
    out.root[std::max(ra, rb)] = std::min(ra, rb);
  };
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u);
      if (u + 1 < width) join(pixel_voxel[i], pixel_voxel[i + 1]);
      if (v + 1 < height) join(pixel_voxel[i], pixel_voxel[i + static_cast<std::size_t>(width)]);
    }
  out.size.assign(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    out.root[v] = find(static_cast<std::uint32_t>(v));
    if (out.object[v]) ++out.size[out.root[v]];
  }
  return out;
}

}  // namespace

TEST_CASE("an organised frame: voxels, centroids and clusters are those of a pixel-by-pixel brute force") {
  // 1100 pixels wide: rows longer than one chunk of kVoxelChunk pixels, so runs cross a chunk's end too.
  // The last box is near (0.455 m, inside one layer of voxels in depth however the noise moves it: about 12
  // pixels a voxel across), so that runs longer than eight pixels occur.
  const int width = 1100, height = 400;
  const std::vector<Box2d> boxes = {{300, 420, 100, 260, 1.2f}, {421, 520, 120, 250, 1.3f}, {700, 1040, 150, 230, 1.25f},
                                    {900, 960, 40, 140, 1.22f}, {100, 200, 300, 380, 0.455f}};
  const std::vector<float> xyz = noisy_frame(width, height, boxes);
  // The default tolerance, and one just over a voxel, at which few pairs of neighbouring voxels are joined,
  // so that a pair listed wrongly, or not at all, changes the components.
  for (const float tolerance : {0.02f, 0.011f})
  for (const bool avx2 : {true, false}) {
    CAPTURE(tolerance);
    CAPTURE(avx2);
    SegmenterConfig config;
    config.min_cluster_points = 20;
    config.tolerance_m = tolerance;
    Segmenter seg(config);
    seg.set_avx2(avx2);
    REQUIRE(seg.segment_organized(xyz.data(), width, height) == Status::kOk);
    REQUIRE(seg.plane().found);
    const BruteForce truth = brute_force(xyz, width, height, config, seg.plane());
    const std::size_t n = truth.object.size();
    REQUIRE(seg.counts().downsampled_points == n);
    REQUIRE(n > 1000);
    std::size_t same = 0;
    for (std::size_t v = 0; v < 3 * n; ++v) same += seg.downsampled()[v] == truth.centroids[v];
    CHECK(same == 3 * n);  // to the bit: the same additions in the same order
    // The clusters are the brute force's components of at least the minimum size, voxel for voxel.
    std::map<std::int32_t, std::uint32_t> cluster_root;
    std::map<std::uint32_t, std::int32_t> root_cluster;
    std::size_t big = 0, wrong = 0;
    for (std::size_t v = 0; v < n; ++v) {
      const bool kept = truth.object[v] && truth.size[truth.root[v]] >= config.min_cluster_points;
      if (kept && truth.root[v] == v) ++big;
      const std::int32_t k = seg.cluster_of(v);
      if ((k >= 0) != kept) ++wrong;
      if (k < 0 || !kept) continue;
      const auto [a, fresh_a] = cluster_root.emplace(k, truth.root[v]);
      const auto [b, fresh_b] = root_cluster.emplace(truth.root[v], k);
      if (a->second != truth.root[v] || b->second != k) ++wrong;
    }
    CHECK(wrong == 0);
    if (tolerance >= 0.02f) CHECK(big >= boxes.size());
    CHECK(seg.cluster_count() == big);
  }
}

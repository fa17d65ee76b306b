// Real Kinect frames from ../shared/data (PCL's test data): the readers against the README's facts, depth
// to points against PCL's own cloud, and the segmentation against PCL's pipeline. Skipped, with a message,
// when the folder is absent.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "algo/objects/segmenter.hpp"
#include "tools/perception/point_cloud.hpp"

using namespace taskrec;

namespace {

const std::string kData = TASKREC_SHARED_DATA;

bool present(const std::string& path) {
  if (std::filesystem::exists(path)) return true;
  MESSAGE("skipped: " << path << " is absent (TASKREC_SHARED_DATA=" << kData << ")");
  return false;
}

std::size_t finite_points(const tools::PointCloud& c) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) n += std::isfinite(c.xyz[3 * i + 2]);
  return n;
}

// PCL 1.13's clusters (Debian libpcl-dev 1.13.0+dfsg-3) on milk_cartoon_all_small_clorox.pcd with 1 cm
// voxels, 1 cm plane distance, 2 cm tolerance and at least 300 points, printed by
//   build/bin/taskrec-pcl-reference ../shared/data/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd
// (tools/perception/pcl_reference_main.cpp; see docs/objects.md).
const float kPclCentroids[][3] = {{0.905626974f, -0.698962406f, 1.79700337f},
                                  {-0.0605928735f, -0.13135286f, 0.780859644f},
                                  {0.168189953f, -0.0730099866f, 0.701440564f},
                                  {-0.220101837f, -0.0167221571f, 0.651598272f}};

// PCL's clusters of at least 300 points on the grabber frame frame_20121214T142255.814212.pcd, the same
// settings (docs/objects.md, "Real frames against PCL").
const float kPclGrabberCentroids[][3] = {
    {0.438f, -0.401f, 1.242f}, {-0.091f, -0.017f, 0.825f}, {0.191f, 0.012f, 0.904f}, {-0.045f, -0.588f, 1.485f}};

double distance(const float* a, Vec3 b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Every cluster of `seg` has one of `pcl` within 3 cm, and every one of `pcl` one of `seg`.
template <std::size_t N>
void check_within_3cm(const objects::Segmenter& seg, const float (&pcl)[N][3]) {
  const std::size_t n = seg.cluster_count();
  CHECK(n == N);
  for (const auto& c : pcl) {
    double best = 1e9;
    for (std::size_t k = 0; k < n; ++k) best = std::min(best, distance(c, seg.cluster_at(k).centroid));
    CHECK(best < 0.03);
  }
  for (std::size_t k = 0; k < n; ++k) {
    double best = 1e9;
    for (const auto& c : pcl) best = std::min(best, distance(c, seg.cluster_at(k).centroid));
    CHECK(best < 0.03);
  }
}

}  // namespace

TEST_CASE("real data: the milk-carton scene reads as an organised 640x480 cloud of 241,407 valid points") {
  const std::string path = kData + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd";
  if (!present(path)) return;
  tools::PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(tools::read_pcd(path, c, error), error);
  CHECK(c.width == 640);
  CHECK(c.height == 480);
  CHECK(c.has_rgb);
  CHECK(finite_points(c) == 241407);
  // The README's derived depth PNG holds z in whole millimetres and the fitted intrinsics are exact.
  const std::string png = kData + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox_depth_mm.png";
  if (!present(png)) return;
  tools::PointCloud d;
  REQUIRE_MESSAGE(tools::read_depth_image(png, objects::Intrinsics{525, 525, 319.5f, 239.5f}, d, error), error);
  double worst = 0;
  std::size_t holes_differ = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const bool a = std::isfinite(c.xyz[3 * i + 2]), b = std::isfinite(d.xyz[3 * i + 2]);
    if (a != b) ++holes_differ;
    if (!a || !b) continue;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::abs(c.xyz[3 * i + k] - d.xyz[3 * i + k])));
  }
  CHECK(holes_differ == 0);
  CHECK(worst < 1e-3);  // the PNG rounds z to 1 mm
}

TEST_CASE("real data: depth to points on PCL's grabber frame matches PCL's own cloud to 1e-6 m") {
  const std::string dir = kData + "/pcl_grabber_sequence/";
  const std::string pcd = dir + "frame_20121214T142255.814212.pcd";
  const std::string tiff = dir + "frame_20121214T142255.814212_depth.tiff";
  if (!present(pcd) || !present(tiff)) return;
  tools::PointCloud ref, ours;
  std::string error;
  REQUIRE_MESSAGE(tools::read_pcd(pcd, ref, error), error);
  REQUIRE_MESSAGE(tools::read_depth_image(tiff, objects::Intrinsics{525, 525, 320, 240}, ours, error), error);
  REQUIRE(ref.size() == ours.size());
  double worst = 0;
  std::size_t holes_differ = 0, valid = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const bool a = std::isfinite(ref.xyz[3 * i + 2]), b = std::isfinite(ours.xyz[3 * i + 2]);
    if (a != b) ++holes_differ;
    if (!a || !b) continue;
    ++valid;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::abs(ref.xyz[3 * i + k] - ours.xyz[3 * i + k])));
  }
  MESSAGE("grabber frame: " << valid << " valid points, largest difference " << worst << " m");
  CHECK(valid > 200000);
  CHECK(holes_differ == 0);
  CHECK(worst <= 1e-6);
}

TEST_CASE("real data: on the milk-carton scene the plane is the floor and the clusters match PCL's within 3 cm") {
  const std::string path = kData + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd";
  if (!present(path)) return;
  tools::PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(tools::read_pcd(path, c, error), error);
  objects::SegmenterConfig config;
  config.min_cluster_points = 300;
  objects::Segmenter seg(config);
  REQUIRE(seg.segment(c.xyz.data(), c.size()) == Status::kOk);
  CHECK(seg.counts().downsampled_points == 25253);  // PCL's VoxelGrid keeps 25,253 points too
  const objects::Plane& p = seg.plane();
  REQUIRE(p.found);
  // The floor: most of the downsampled points, seen from above (the normal points up, -y in the camera
  // frame, tilted towards the camera), about 0.47 m from the camera's centre along the normal.
  CHECK(p.inliers > seg.counts().downsampled_points * 8 / 10);
  CHECK(p.b < -0.8f);
  CHECK(p.d == doctest::Approx(0.4665).epsilon(0.01));
  check_within_3cm(seg, kPclCentroids);
}


TEST_CASE("real data: the organised path on the milk-carton and grabber frames matches PCL's clusters within 3 cm") {
  const std::string milk = kData + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd";
  const std::string grabber = kData + "/pcl_grabber_sequence/frame_20121214T142255.814212.pcd";
  if (!present(milk) || !present(grabber)) return;
  objects::SegmenterConfig config;
  config.min_cluster_points = 300;
  objects::Segmenter seg(config);
  tools::PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(tools::read_pcd(milk, c, error), error);
  REQUIRE(seg.segment_organized(c.xyz.data(), c.width, c.height) == Status::kOk);
  REQUIRE(seg.plane().found);
  CHECK(seg.plane().b < -0.8f);  // the floor, as PCL's
  CHECK(seg.plane().d == doctest::Approx(0.4665).epsilon(0.01));
  check_within_3cm(seg, kPclCentroids);
  // The plane kept on the next frame (the loop's case) gives the same clusters.
  REQUIRE(seg.segment_organized(c.xyz.data(), c.width, c.height, true) == Status::kOk);
  CHECK(seg.counts().plane_kept);
  check_within_3cm(seg, kPclCentroids);
  REQUIRE_MESSAGE(tools::read_pcd(grabber, c, error), error);
  REQUIRE(seg.segment_organized(c.xyz.data(), c.width, c.height) == Status::kOk);
  check_within_3cm(seg, kPclGrabberCentroids);
}

TEST_CASE("real data: the organised path gives the same voxels and clusters with and without the AVX2 kernels") {
  const std::string milk = kData + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd";
  if (!present(milk)) return;
  tools::PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(tools::read_pcd(milk, c, error), error);
  objects::Segmenter a(objects::SegmenterConfig{}), b(objects::SegmenterConfig{});
  b.set_avx2(false);  // SSE2 and scalar
  REQUIRE(a.segment_organized(c.xyz.data(), c.width, c.height) == Status::kOk);
  REQUIRE(b.segment_organized(c.xyz.data(), c.width, c.height) == Status::kOk);
  CHECK(a.counts().input_points == b.counts().input_points);
  CHECK(a.counts().cropped_points == b.counts().cropped_points);
  REQUIRE(a.counts().downsampled_points == b.counts().downsampled_points);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < 3 * a.counts().downsampled_points; ++i) differ += a.downsampled()[i] != b.downsampled()[i];
  CHECK(differ == 0);
  REQUIRE(a.cluster_count() == b.cluster_count());
  for (std::size_t k = 0; k < a.cluster_count(); ++k) CHECK(a.cluster_at(k).points == b.cluster_at(k).points);
  // The unorganised path too (its keys four at a time with SSE2).
  REQUIRE(a.segment(c.xyz.data(), c.size()) == Status::kOk);
  REQUIRE(b.segment(c.xyz.data(), c.size()) == Status::kOk);
  REQUIRE(a.counts().downsampled_points == b.counts().downsampled_points);
  differ = 0;
  for (std::size_t i = 0; i < 3 * a.counts().downsampled_points; ++i) differ += a.downsampled()[i] != b.downsampled()[i];
  CHECK(differ == 0);
}

// No heap allocation per frame: a counting operator new (firmware_like/alloc_counter.cpp) around the
// segmentation and depth to points, after construction; recognition and tracking after configure().
#include <doctest/doctest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "algo/objects/depth_to_points.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "algo/objects/tracker.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "tests/objects/synthetic_scene.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "tools/perception/point_cloud.hpp"

using namespace taskrec;

TEST_CASE("segmentation and depth to points allocate nothing per frame") {
  using taskrec::test::PlaneFrame;
  const PlaneFrame f(Eigen::Vector3d(0, -1, -0.3), 0.7);
  test::Scene s;
  add_plane(s, f, 1.0, 0.004);
  add_box(s, f, 0.1, 0.0, 0.1, 0.1, 0.1, 0.0, 0.004);
  add_box(s, f, -0.2, 0.1, 0.05, 0.1, 0.2, 0.0, 0.004);
  std::vector<std::uint16_t> depth(640 * 480, 1000);
  std::vector<float> xyz(3 * depth.size());
  objects::Segmenter seg(objects::SegmenterConfig{});
  const std::size_t before = allocation_count();
  for (int frame = 0; frame < 3; ++frame) {
    REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
    objects::depth_to_points(depth.data(), 640, 480, objects::Intrinsics{}, 0.001f, xyz.data());
    REQUIRE(seg.segment(xyz.data(), depth.size()) == Status::kOk);
  }
  CHECK(allocation_count() - before == 0);
  // The counter counts: the same scene copied allocates.
  const std::size_t mark = allocation_count();
  std::vector<float> copy = s.xyz;
  CHECK(allocation_count() - mark == 1);
}

TEST_CASE("real data: the milk-carton frame segments without allocating") {
  const std::string path = std::string(TASKREC_SHARED_DATA) + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox.pcd";
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: " << path << " is absent");
    return;
  }
  tools::PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(tools::read_pcd(path, c, error), error);
  objects::Segmenter seg(objects::SegmenterConfig{});
  const std::size_t before = allocation_count();
  for (int frame = 0; frame < 2; ++frame) REQUIRE(seg.segment(c.xyz.data(), c.size()) == Status::kOk);
  for (int frame = 0; frame < 3; ++frame)
    REQUIRE(seg.segment_organized(c.xyz.data(), c.width, c.height, frame > 0) == Status::kOk);
  CHECK(allocation_count() - before == 0);
  CHECK(seg.cluster_count() > 0);
}

TEST_CASE("recognition and tracking allocate nothing per frame after configure") {
  using taskrec::test::PlaneFrame;
  objects::ObjectModel model;
  std::string error;
  REQUIRE_MESSAGE(io::load_objects_model(std::string(TASKREC_SOURCE_DIR) + "/config/objects_svm.yaml", model, error),
                  error);
  auto rec = std::make_unique<objects::ObjectRecognizer>();
  REQUIRE(rec->configure(model) == Status::kOk);
  auto tracker = std::make_unique<objects::Tracker>();
  const PlaneFrame f(Eigen::Vector3d(0, -1, -0.3), 0.7);
  test::Scene s;
  add_plane(s, f, 1.0, 0.004);
  add_box(s, f, 0.1, 0.0, 0.1, 0.1, 0.1, 0.0, 0.004);
  add_box(s, f, -0.2, 0.1, 0.05, 0.1, 0.2, 0.0, 0.004);
  const std::vector<std::uint8_t> rgb(3 * s.size(), 128);
  objects::Segmenter seg(objects::SegmenterConfig{});
  REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
  REQUIRE(seg.cluster_count() == 2);
  float descriptor[objects::kDescriptorLength];
  objects::ClassProbability best[3];
  objects::TrackEstimate est;
  const std::size_t before = allocation_count();
  for (int frame = 0; frame < 3; ++frame) {
    REQUIRE(seg.segment(s.xyz.data(), s.size()) == Status::kOk);
    REQUIRE(rec->gather(s.xyz.data(), rgb.data(), s.size(), seg) == Status::kOk);
    for (std::size_t k = 0; k < seg.cluster_count(); ++k) {
      REQUIRE(rec->describe(k, descriptor) == Status::kOk);
      REQUIRE(rec->classify(descriptor, best, 3) == Status::kOk);
    }
    const Vec3 centre = rec->centre(0, best[0].label);
    if (frame == 0) REQUIRE(tracker->init(centre, rec->cluster_points(0), rec->cluster_size(0), &centre) == Status::kOk);
    REQUIRE(tracker->step(seg.downsampled(), seg.counts().downsampled_points, &centre, est) == Status::kOk);
  }
  CHECK(allocation_count() - before == 0);
}

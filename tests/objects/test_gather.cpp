// The recogniser's colour gather on an organised frame: restricted to the clusters' image boxes it gives
// every cluster the same descriptor, bit for bit, as the scan of the whole frame; at stride 2 it looks at
// a quarter of those pixels and the colours stay close.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"

using namespace taskrec;

namespace {

// A pinhole camera (Kinect intrinsics) 0.3 m above a table (the plane y = 0.3, camera frame), looking
// along it; on the table three balls of radius 4, 5 and 6 cm, red, green and blue; the table grey with
// a pattern.
struct Frame {
  static constexpr std::size_t kWidth = 640, kHeight = 480;
  std::vector<float> xyz = std::vector<float>(3 * kWidth * kHeight);
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(3 * kWidth * kHeight);
  Frame() {
    const double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
    const double balls[3][4] = {{-0.15, 0.26, 1.0, 0.04}, {0.05, 0.25, 1.1, 0.05}, {0.2, 0.24, 0.9, 0.06}};
    const std::uint8_t colours[3][3] = {{200, 30, 40}, {40, 180, 60}, {30, 60, 200}};
    for (std::size_t v = 0; v < kHeight; ++v)
      for (std::size_t u = 0; u < kWidth; ++u) {
        const double dx = (static_cast<double>(u) - cx) / fx, dy = (static_cast<double>(v) - cy) / fy;
        double t = dy > 0 ? 0.3 / dy : 1e9;  // the table
        int hit = -1;
        for (int b = 0; b < 3; ++b) {  // |t d - c|^2 = r^2, the nearer root
          const double* c = balls[b];
          const double a = dx * dx + dy * dy + 1, bb = -2 * (dx * c[0] + dy * c[1] + c[2]);
          const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - c[3] * c[3];
          const double disc = bb * bb - 4 * a * cc;
          if (disc < 0) continue;
          const double tb = (-bb - std::sqrt(disc)) / (2 * a);
          if (tb > 0 && tb < t) t = tb, hit = b;
        }
        float* p = &xyz[3 * (v * kWidth + u)];
        std::uint8_t* c = &rgb[3 * (v * kWidth + u)];
        if (t > 3.0) {
          p[0] = p[1] = p[2] = std::nanf("");
          continue;
        }
        p[0] = static_cast<float>(t * dx), p[1] = static_cast<float>(t * dy), p[2] = static_cast<float>(t);
        for (int a = 0; a < 3; ++a)
          c[a] = hit >= 0 ? static_cast<std::uint8_t>(colours[hit][a] + (u + v) % 7)
                          : static_cast<std::uint8_t>(120 + (u / 8 + v / 8) % 2 * 40);
      }
  }
};

}  // namespace

TEST_CASE("gather: the clusters' image boxes give the whole frame's colours, bit for bit") {
  const auto frame = std::make_unique<Frame>();
  objects::Segmenter seg(objects::SegmenterConfig{});
  REQUIRE(seg.segment_organized(frame->xyz.data(), Frame::kWidth, Frame::kHeight) == Status::kOk);
  REQUIRE(seg.cluster_count() == 3);
  auto whole = std::make_unique<objects::ObjectRecognizer>(), boxes = std::make_unique<objects::ObjectRecognizer>();
  REQUIRE(whole->gather(frame->xyz.data(), frame->rgb.data(), Frame::kWidth * Frame::kHeight, seg) == Status::kOk);
  REQUIRE(boxes->gather_organized(frame->xyz.data(), frame->rgb.data(), Frame::kWidth, Frame::kHeight, seg, 1) ==
          Status::kOk);
  CHECK(whole->gathered_points() == Frame::kWidth * Frame::kHeight);
  const std::size_t in_boxes = boxes->gathered_points();
  CHECK(in_boxes < whole->gathered_points() / 5);  // three balls of a few thousand pixels each
  std::vector<float> a(objects::kDescriptorLength), b(objects::kDescriptorLength);
  for (std::size_t k = 0; k < seg.cluster_count(); ++k) {
    REQUIRE(whole->describe(k, a.data()) == Status::kOk);
    REQUIRE(boxes->describe(k, b.data()) == Status::kOk);
    CAPTURE(k);
    CHECK(a == b);
    // The ball's colour reached the descriptor: the colour histogram is not all dark.
    CHECK(a[objects::kColourOffset + objects::kDarkColour] < 0.5f);
  }
  // Every second pixel of every second row: a quarter of the points, colours within a few percent.
  REQUIRE(boxes->gather_organized(frame->xyz.data(), frame->rgb.data(), Frame::kWidth, Frame::kHeight, seg, 2) ==
          Status::kOk);
  CHECK(boxes->gathered_points() <= in_boxes / 4 + Frame::kHeight);
  CHECK(boxes->gathered_points() >= in_boxes / 4 - Frame::kHeight);
  for (std::size_t k = 0; k < seg.cluster_count(); ++k) {
    REQUIRE(whole->describe(k, a.data()) == Status::kOk);
    REQUIRE(boxes->describe(k, b.data()) == Status::kOk);
    double l1 = 0;
    for (std::size_t i = objects::kColourOffset; i < objects::kColourOffset + objects::kColours; ++i) l1 += std::fabs(a[i] - b[i]);
    CAPTURE(k);
    CHECK(l1 < 0.05);
  }
  CHECK(boxes->gather_organized(frame->xyz.data(), frame->rgb.data(), Frame::kWidth, Frame::kHeight, seg, 3) ==
        Status::kInvalidArgument);
}

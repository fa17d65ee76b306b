// Bad input: zero depth, no person, a wall, speckle, wrong sizes and settings give a status and an untracked
// skeleton with every confidence 0, never invented joints.
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "algo/body/depth_skeleton.hpp"
#include "tests/body/body_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

namespace {

void require_untracked(const body::Skeleton& s) {
  CHECK_FALSE(s.tracked);
  for (const auto& j : s.joints) {
    CHECK(j.confidence == 0.0f);
    CHECK(j.x == 0.0f);
    CHECK(j.y == 0.0f);
    CHECK(j.z == 0.0f);
  }
}

body::DepthSkeleton configured() {
  body::DepthSkeleton t;
  REQUIRE(t.configure(body::DepthSkeletonConfig{}, 640, 480) == body::BodyStatus::kOk);
  return t;
}

}  // namespace

TEST_CASE("depth skeleton: an all-zero frame is no depth, with no joints") {
  body::DepthSkeleton t = configured();
  std::vector<std::uint16_t> zero(640 * 480, 0);
  body::Skeleton s;
  s.tracked = true;
  s.joints[0].confidence = 1;
  CHECK(t.track(zero.data(), 640, 480, s) == body::BodyStatus::kNoDepth);
  require_untracked(s);
}

TEST_CASE("depth skeleton: the empty kitchen against its learned background has no person") {
  const auto config = testing::default_config();
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  body::DepthSkeleton t;
  REQUIRE(t.configure(tools::skeleton_config(config), 640, 480) == body::BodyStatus::kOk);
  std::vector<std::uint16_t> frame;
  for (std::uint64_t k = 0; k < 5; ++k) {
    tools::render_empty_kitchen(config, scenario, 1000 + k, frame);
    REQUIRE(t.learn_background(frame.data(), 640, 480) == body::BodyStatus::kOk);
  }
  // Another noise draw of the same empty room.
  tools::render_empty_kitchen(config, scenario, 77, frame);
  body::Skeleton s;
  CHECK(t.track(frame.data(), 640, 480, s) == body::BodyStatus::kNoPerson);
  require_untracked(s);
  CHECK(t.counts().valid_nodes > 10000);  // the room is there: it is the person that is missing
}

TEST_CASE("depth skeleton: a wall filling the view is no person") {
  body::DepthSkeleton t = configured();
  std::vector<std::uint16_t> wall(640 * 480, 2500);
  body::Skeleton s;
  CHECK(t.track(wall.data(), 640, 480, s) == body::BodyStatus::kNoPerson);
  require_untracked(s);
  CHECK(t.counts().components == 1);  // one connected surface, too large for a person
}

TEST_CASE("depth skeleton: speckle of unrelated depths is no person") {
  body::DepthSkeleton t = configured();
  std::vector<std::uint16_t> speckle(640 * 480);
  std::uint32_t x = 12345;
  for (auto& d : speckle) {
    x = x * 1664525u + 1013904223u;
    d = static_cast<std::uint16_t>(500 + (x >> 16) % 3500);  // 0.5 to 4 m, every pixel independent
  }
  body::Skeleton s;
  CHECK(t.track(speckle.data(), 640, 480, s) == body::BodyStatus::kNoPerson);
  require_untracked(s);
}

TEST_CASE("depth skeleton: a person, then a zero frame: the joints are not carried over") {
  const auto config = testing::default_config();
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  tools::SimCheck r;
  std::string error;
  // Ten frames with the person: the tracker finds them.
  auto short_run = scenario;
  short_run.steps = 1;
  short_run.script[0].frames = 10;
  body::DepthSkeleton t;
  REQUIRE(t.configure(tools::skeleton_config(config), 640, 480) == body::BodyStatus::kOk);
  std::vector<std::uint16_t> frame;
  tools::render_empty_kitchen(config, scenario, 5, frame);
  REQUIRE(t.learn_background(frame.data(), 640, 480) == body::BodyStatus::kOk);
  std::vector<std::uint16_t> last;
  REQUIRE(tools::check_on_scenario(config, short_run, tools::skeleton_config(config), 1, r, error,
                                   [&](std::uint64_t, const std::uint16_t* d, const body::DepthSkeleton&,
                                       const body::Skeleton&, const hal::Skeleton&) { last.assign(d, d + 640 * 480); }));
  REQUIRE(r.tracked == 10);
  body::Skeleton s;
  REQUIRE(t.track(last.data(), 640, 480, s) == body::BodyStatus::kOk);
  CHECK(s.tracked);
  const std::vector<std::uint16_t> zero(640 * 480, 0);
  CHECK(t.track(zero.data(), 640, 480, s) == body::BodyStatus::kNoDepth);
  require_untracked(s);
}

TEST_CASE("depth skeleton: wrong sizes, a null frame and settings out of range are refused") {
  body::DepthSkeleton t;
  std::vector<std::uint16_t> d(640 * 480, 1000);
  body::Skeleton s;
  CHECK(t.track(d.data(), 640, 480, s) == body::BodyStatus::kInvalidArgument);  // not configured
  require_untracked(s);
  REQUIRE(t.configure(body::DepthSkeletonConfig{}, 640, 480) == body::BodyStatus::kOk);
  CHECK(t.track(nullptr, 640, 480, s) == body::BodyStatus::kInvalidArgument);
  CHECK(t.track(d.data(), 320, 240, s) == body::BodyStatus::kInvalidArgument);
  CHECK(t.learn_background(d.data(), 640, 479) == body::BodyStatus::kInvalidArgument);
  body::DepthSkeletonConfig c;
  c.step = 1;  // 640 x 480 nodes: above capacity::kMaxBodyGraphNodes
  CHECK(t.configure(c, 640, 480) == body::BodyStatus::kInvalidArgument);
  c = body::DepthSkeletonConfig{};
  c.smoothing = 0;
  CHECK(t.configure(c, 640, 480) == body::BodyStatus::kInvalidArgument);
  c = body::DepthSkeletonConfig{};
  c.extrema = capacity::kMaxGeodesicExtrema + 1;
  CHECK(t.configure(c, 640, 480) == body::BodyStatus::kInvalidArgument);
  c = body::DepthSkeletonConfig{};
  c.fx = 0;
  CHECK(t.configure(c, 640, 480) == body::BodyStatus::kInvalidArgument);
}

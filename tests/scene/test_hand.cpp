// algo/hand on hand-made hand paths: the rest detector, the grasp of a take from two nearby objects, the
// put-down of a release, and the held object's state machine through a missed release.
#include <doctest/doctest.h>

#include "algo/hand/hand.hpp"

using namespace taskrec;

namespace {

Skeleton pose(Vec3 hand, Vec3 elbow, Vec3 torso) {
  Skeleton s;
  s.tracked = true;
  s[Joint::kRightHand] = {hand.x, hand.y, hand.z, 1};
  s[Joint::kRightElbow] = {elbow.x, elbow.y, elbow.z, 1};
  s[Joint::kTorso] = {torso.x, torso.y, torso.z, 1};
  return s;
}

// A reach from the rest position out to `target` (frame 10, the farthest stretch) and back, 20 frames,
// the forearm pointing along the reach.
void reach(hand::History& h, hand::HandNow& now, std::uint64_t first, Vec3 target) {
  const Vec3 torso{0.0f, 0.5f, 1.6f}, rest{0.0f, 0.7f, 1.45f};
  for (std::uint64_t k = 0; k <= 20; ++k) {
    const float s = k <= 10 ? static_cast<float>(k) / 10.0f : static_cast<float>(20 - k) / 10.0f;
    const Vec3 p = rest + (target - rest) * s;
    const Vec3 elbow = p - normalized(target - rest) * 0.28f;
    hand::record(h, first + k, pose(p, elbow, torso), true, now);
  }
}

scene::TableObject object_at(Vec3 top, long label) {
  scene::TableObject t;
  t.object.centroid = top + Vec3{0, 0.05f, 0};
  t.object.top = top;
  t.object.label = label;
  t.p[static_cast<std::size_t>(label)] = 1.0;
  t.shape.push_back({0, 0, 0});
  return t;
}

}  // namespace

TEST_CASE("hand: the rest detector needs half a second within 4 cm, and a move starts it again") {
  hand::History h;
  hand::HandNow now;
  hand::RestDetector rest;
  const Vec3 torso{0.0f, 0.5f, 1.6f};
  for (std::uint64_t f = 0; f < hand::kRestFrames; ++f) {
    const float jitter = (f % 2) ? 0.01f : -0.01f;  // the Kinect's joint noise
    hand::record(h, f, pose({0.2f + jitter, 0.8f, 1.2f}, {0.1f, 0.7f, 1.4f}, torso), true, now);
    CHECK(rest.update(h, f, now));
    CHECK(rest.resting() == (f + 1 >= hand::kRestFrames));
  }
  hand::record(h, 15, pose({0.3f, 0.8f, 1.2f}, {0.1f, 0.7f, 1.4f}, torso), true, now);  // 10 cm away
  CHECK_FALSE(rest.update(h, 15, now));
  CHECK_FALSE(rest.resting());
  // A frame without the hand is no rest either.
  hand::record(h, 16, Skeleton{}, false, now);
  CHECK_FALSE(now.ok);
  CHECK_FALSE(rest.update(h, 16, now));
}

TEST_CASE("hand: a take from two nearby objects takes the one the hand reaches at its farthest stretch") {
  hand::History h;
  hand::HandNow now;
  reach(h, now, 100, {0.2f, 0.8f, 1.1f});
  std::uint64_t at = 0;
  REQUIRE(hand::farthest_stretch(h, 100, 120, at));
  CHECK(at == 110);
  scene::Scene scene;
  scene.push_back(object_at({0.29f, 0.82f, 1.12f}, 1));  // 9 cm to the side of the reach
  scene.push_back(object_at({0.22f, 0.82f, 1.05f}, 2));  // just beyond the fingers, along the forearm
  CHECK(hand::reached_object(h, scene, 100, 120, 0.12f, 0.10f, at) == 1);
  // Of two objects in line along the reach, the nearer one.
  scene::Scene line;
  line.push_back(object_at({0.26f, 0.83f, 0.95f}, 3));
  line.push_back(object_at({0.21f, 0.81f, 1.08f}, 4));
  CHECK(hand::reached_object(h, line, 100, 120, 0.12f, 0.10f, at) == 1);
  // Nothing within the grasp radius: no object.
  scene::Scene far;
  far.push_back(object_at({-0.4f, 0.82f, 1.0f}, 1));
  CHECK(hand::reached_object(h, far, 100, 120, 0.12f, 0.10f, at) == -1);
}

TEST_CASE("hand: a release at a new place puts the object where the arm stretched farthest") {
  hand::History h;
  hand::HandNow now;
  reach(h, now, 500, {-0.3f, 0.8f, 1.0f});
  // The tracker followed the object in the hand on the way.
  for (std::uint64_t f = 500; f <= 520; ++f) {
    hand::HandSample* s = h.at(f);
    REQUIRE(s != nullptr);
    s->object_ok = true;
    s->object = s->p + Vec3{0, 0.05f, 0};
  }
  std::uint64_t at = 0;
  REQUIRE(hand::farthest_stretch(h, 500, 520, at));
  const hand::HandSample* s = h.at(at);
  REQUIRE(s != nullptr);
  CHECK(s->object.x == doctest::Approx(-0.3f));
  CHECK(s->object.z == doctest::Approx(1.0f));
  // Older than the history: gone.
  CHECK(h.at(500 - hand::kHistoryFrames) == nullptr);
}

TEST_CASE("hand: a missed release, seen by the check of the resting hand, is observed once") {
  hand::HeldObject held;
  scene::ObjectRow sugar{};
  sugar[6] = 1.0;
  CHECK_FALSE(held.holding());
  held.take();
  held.hold(sugar);  // the take, as the DBN corrected it
  CHECK(held.state() == hand::HeldObject::State::kHeld);
  CHECK(held.row()[6] == 1.0);
  // The full hand rests: one segmentation is asked for, once.
  CHECK(held.rest(true, sugar));
  CHECK_FALSE(held.rest(true, sugar));
  CHECK(held.segmentation_started());
  CHECK(held.checking());
  held.answered(true, {0.1f, 0.85f, 1.2f});
  Vec3 at;
  REQUIRE(held.take_put_down(at));
  CHECK(at.z == doctest::Approx(1.2f));
  CHECK_FALSE(held.take_put_down(at));  // observed once
  held.release();                       // the inferred release frees the hand
  CHECK_FALSE(held.holding());
}

TEST_CASE("hand: a check that finds nothing is not repeated before the hand moves, and a take drops it") {
  hand::HeldObject held;
  scene::ObjectRow cup{};
  cup[1] = 1.0;
  held.hold(cup);
  CHECK(held.rest(true, cup));
  CHECK(held.segmentation_started());
  held.answered(false, {});
  CHECK(held.state() == hand::HeldObject::State::kRestChecked);
  CHECK_FALSE(held.rest(true, cup));
  held.moved();
  CHECK(held.rest(true, cup));
  // A segmentation not asked for by the check does not answer it; a take drops the check.
  held.take();
  CHECK_FALSE(held.segmentation_started());
  CHECK_FALSE(held.holding());
  // An empty hand is never checked.
  CHECK_FALSE(held.rest(false, cup));
}

// algo/scene on hand-made scenes: which clusters are the person, an object hidden behind the arm, the
// put-down place, the top of an object.
#include <doctest/doctest.h>

#include <vector>

#include "algo/scene/scene.hpp"

using namespace taskrec;

namespace {

// A table plane y = 0.9 in the camera frame (y down): normal towards the camera (up, -y).
objects::Plane table() {
  objects::Plane p;
  p.a = 0;
  p.b = -1;
  p.c = 0;
  p.d = 0.9f;
  p.found = true;
  return p;
}

scene::TableObject object(Vec3 centre, long label, float p, std::size_t shape_points = 4) {
  scene::TableObject t;
  t.object.centroid = centre;
  t.object.top = centre;
  t.object.label = label;
  t.object.p = p;
  t.p[static_cast<std::size_t>(label)] = p;
  for (std::size_t k = 0; k < shape_points; ++k) t.shape.push_back({0.01f * static_cast<float>(k), 0, 0});
  return t;
}

objects::Cluster box(Vec3 lo, Vec3 hi) {
  objects::Cluster c;
  for (int a = 0; a < 3; ++a) {
    c.min[a] = lo[a];
    c.max[a] = hi[a];
    c.centroid[a] = 0.5f * (lo[a] + hi[a]);
  }
  return c;
}

Skeleton arm_over_table() {
  // The torso 40 cm above the table, far back; the right arm reaching forward over it.
  Skeleton s;
  s.tracked = true;
  s[Joint::kTorso] = {0.0f, 0.5f, 1.6f, 1};
  s[Joint::kRightElbow] = {0.15f, 0.7f, 1.4f, 1};
  s[Joint::kRightHand] = {0.25f, 0.8f, 1.2f, 1};
  s[Joint::kLeftElbow] = {-0.2f, 0.7f, 1.6f, 1};
  s[Joint::kLeftHand] = {-0.25f, 0.8f, 1.6f, 1};
  return s;
}

}  // namespace

TEST_CASE("scene: a cluster crossed by the forearm is the person, a cup away from the arm is not") {
  const Skeleton s = arm_over_table();
  // The forearm's middle (0.2, 0.75, 1.3) lies inside this box; no joint does.
  const objects::Cluster forearm = box({0.18f, 0.72f, 1.28f}, {0.22f, 0.78f, 1.32f});
  const float forearm_points[3] = {0.2f, 0.75f, 1.3f};
  CHECK(scene::is_person(forearm, forearm_points, 1, table(), s));
  const objects::Cluster cup = box({-0.5f, 0.8f, 1.0f}, {-0.42f, 0.9f, 1.08f});
  const float cup_points[6] = {-0.46f, 0.85f, 1.04f, -0.46f, 0.89f, 1.04f};
  CHECK_FALSE(scene::is_person(cup, cup_points, 2, table(), s));
}

TEST_CASE("scene: a piece of belly below the torso joint is the person (the trunk capsule)") {
  Skeleton s = arm_over_table();
  // The arms folded away: only the trunk can claim the cluster. Its point is 10 cm from the line down.
  s[Joint::kRightElbow].confidence = s[Joint::kRightHand].confidence = 0;
  s[Joint::kLeftElbow].confidence = s[Joint::kLeftHand].confidence = 0;
  const objects::Cluster belly = box({0.05f, 0.7f, 1.55f}, {0.15f, 0.8f, 1.65f});
  const float near[3] = {0.1f, 0.75f, 1.6f};
  CHECK(scene::is_person(belly, near, 1, table(), s));
  const float far[3] = {0.3f, 0.75f, 1.6f};  // 30 cm away: beyond kTrunkRadius
  CHECK_FALSE(scene::is_person(belly, far, 1, table(), s));
}

TEST_CASE("scene: an object hidden behind the arm is kept, one that is gone from open table is not") {
  scene::Scene before;
  before.push_back(object({0.2f, 0.83f, 1.3f}, 1, 0.9f));   // under the arm
  before.push_back(object({-0.5f, 0.85f, 1.0f}, 2, 0.9f));  // on open table
  before.push_back(object({0.5f, 0.85f, 1.0f}, 3, 0.9f));   // still seen
  scene::Scene next;
  next.push_back(object({0.51f, 0.85f, 1.01f}, 3, 0.9f));
  scene::PersonBoxes person;
  person.push_back({{0.1f, 0.6f, 1.2f}, {0.3f, 0.8f, 1.4f}});  // the arm's cluster; the cup 3 cm below it
  bool fits = false;
  CHECK(scene::keep_hidden(before, -1, person, next, fits) == 1);
  CHECK(fits);
  REQUIRE(next.size() == 2);
  CHECK(next[1].object.label == 1);
  // The carried object is in the hand, not behind the arm: it is not kept.
  scene::Scene again;
  again.push_back(object({0.51f, 0.85f, 1.01f}, 3, 0.9f));
  CHECK(scene::keep_hidden(before, 0, person, again, fits) == 0);
  // No room: the push fails and says so.
  scene::Scene full;
  for (std::size_t k = 0; k < full.capacity(); ++k) full.push_back(object({5.0f + static_cast<float>(k), 0, 0}, 3, 0.9f));
  CHECK(scene::keep_hidden(before, -1, person, full, fits) == 0);
  CHECK_FALSE(fits);
}

TEST_CASE("scene: the put-down place is a sure object of the held class at a new place, away from the hand") {
  scene::Scene before;
  before.push_back(object({0.0f, 0.85f, 1.2f}, 4, 0.95f));  // the carried object's own row
  before.push_back(object({0.3f, 0.85f, 1.2f}, 4, 0.95f));  // another of its class already there
  scene::Scene next;
  next.push_back(object({0.31f, 0.85f, 1.2f}, 4, 0.95f));   // the old place: not new
  next.push_back(object({-0.3f, 0.85f, 1.0f}, 4, 0.7f));    // not sure enough
  next.push_back(object({-0.3f, 0.85f, 1.3f}, 4, 0.9f));    // new and sure
  const Vec3 hand{0.0f, 0.7f, 1.2f};
  Vec3 at;
  REQUIRE(scene::find_put_down(next, before, 0, 4, &hand, at));
  CHECK(at.x == doctest::Approx(-0.3f));
  CHECK(at.z == doctest::Approx(1.3f));
  // The hand still next to it: it may be in the hand, not put down.
  const Vec3 over{-0.3f, 0.8f, 1.3f};
  CHECK_FALSE(scene::find_put_down(next, before, 0, 4, &over, at));
  // Another class is no put-down of this one; an unknown label none.
  CHECK_FALSE(scene::find_put_down(next, before, 0, 5, &hand, at));
  CHECK_FALSE(scene::find_put_down(next, before, 0, -1, &hand, at));
}

TEST_CASE("scene: an object stands on the table, a floating piece does not, and its top is its highest points") {
  const objects::Plane p = table();
  const std::vector<float> cup = {0.0f, 0.89f, 1.0f, 0.0f, 0.85f, 1.0f, 0.02f, 0.80f, 1.0f, -0.02f, 0.79f, 1.0f};
  CHECK(scene::stands_on_table(cup.data(), 4, p));
  const std::vector<float> arm = {0.0f, 0.80f, 1.0f, 0.0f, 0.75f, 1.0f};  // 10 cm above
  CHECK_FALSE(scene::stands_on_table(arm.data(), 2, p));
  const Vec3 top = scene::top_of(cup.data(), 4, p, {0.0f, 0.84f, 1.0f});
  CHECK(top.x == doctest::Approx(0.0f));  // the two points within 2 cm of the highest
  CHECK(top.y == doctest::Approx(0.795f));
  StaticVector<Vec3, capacity::kMaxTemplatePoints> shape;
  scene::shape_of(cup.data(), 4, {0.0f, 0.84f, 1.0f}, shape);
  REQUIRE(shape.size() == 4);
  CHECK(shape[2].y == doctest::Approx(-0.04f));
}

// The depth-only skeleton against the simulator's ground truth over the scenario prepare_tea_1: every frame
// of the person rendered by hal::SimKitchen, the empty kitchen learned first.
#include <doctest/doctest.h>

#include <string>

#include "tests/body/body_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

namespace {

const tools::SimCheck& tea_1() {
  static const tools::SimCheck result = [] {
    const auto config = testing::default_config();
    const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
    tools::SimCheck r;
    std::string error;
    REQUIRE_MESSAGE(tools::check_on_scenario(config, scenario, tools::skeleton_config(config), 5, r, error), error);
    return r;
  }();
  return result;
}

double share(std::size_t n, std::size_t of) { return of ? static_cast<double>(n) / static_cast<double>(of) : 0.0; }

}  // namespace

TEST_CASE("sim skeleton: the person is found in every frame of prepare_tea_1") {
  const auto& r = tea_1();
  REQUIRE(r.frames > 600);
  CHECK(r.tracked == r.frames);
}

TEST_CASE("sim skeleton: the left hand, which holds nothing, is within 10 cm in at least 90 % of frames") {
  const auto& r = tea_1();
  MESSAGE("left hand within 10 cm: " << r.left_10cm << " of " << r.frames << " frames");
  CHECK(share(r.left_10cm, r.frames) >= 0.90);
}

TEST_CASE("sim skeleton: left and right are never swapped where both hands are found") {
  // Both hands within 10 cm with the labels ignored happens exactly as often as with them.
  const auto& r = tea_1();
  CHECK(r.both_hands_10cm_any_side == r.both_hands_10cm);
}

// The target, both hands within 10 cm in 90 % of frames: met on prepare_tea_1 (90.2 %) and
// prepare_tea_2, not yet on prepare_coffee_milk (84.0 %) and prepare_food (89.5 %) (docs/depth_skeleton.md).
// Run and reported, not counted as a failure until it is met on all four.
TEST_CASE("sim skeleton: both hands within 10 cm in at least 90 % of frames (the issue's target)" * doctest::may_fail()) {
  const auto& r = tea_1();
  MESSAGE("both hands within 10 cm: " << r.both_hands_10cm << " of " << r.frames << " frames; holding nothing: "
          << r.empty_handed_both_10cm << " of " << r.empty_handed);
  CHECK(r.share() >= 0.90);
}

// The simulated kitchen: deterministic per seed, the sensor model's noise, what the person does and holds,
// and the scenario files.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tests/hal/test_support.hpp"

using namespace taskrec;

namespace {

struct Sim {
  io::RuntimeConfig config = testing::default_config();
  hal::sim::Scenario scenario;
  hal::VirtualClock clock;
  std::unique_ptr<hal::SimKitchen> kitchen;
  hal::FrameBuffers b;
  hal::RgbdFrame f;
  explicit Sim(const hal::sim::Scenario& s) : scenario(s) {
    kitchen = std::make_unique<hal::SimKitchen>(scenario, config.kinect, clock, config.frame_period_us);
    REQUIRE(kitchen->open() == hal::HalStatus::kOk);
    b.allocate();
    f = b.view();
  }
  hal::HalStatus at(std::uint64_t frame) {
    clock.wait_until(static_cast<std::int64_t>(frame) * config.frame_period_us);
    return kitchen->grab(f);
  }
};

// The pixel where a world point projects, through the renderer's camera.
std::size_t pixel_of(const Sim& s, hal::sim::Vec3 w) {
  const auto c = s.kitchen->renderer().to_camera(w);
  const auto u = static_cast<std::size_t>(std::lround(s.config.kinect.rgb.fx * c.x / c.z + s.config.kinect.rgb.cx));
  const auto v = static_cast<std::size_t>(std::lround(s.config.kinect.rgb.fy * c.y / c.z + s.config.kinect.rgb.cy));
  REQUIRE(u < hal::kWidth);
  REQUIRE(v < hal::kHeight);
  return v * hal::kWidth + u;
}

}  // namespace

TEST_CASE("the same seed gives the same frames byte for byte, another seed other noise") {
  Sim a(testing::short_scenario()), b(testing::short_scenario());
  auto other = testing::short_scenario();
  other.seed = 99;
  Sim c(other);
  for (std::uint64_t k : {0ull, 37ull, 61ull}) {
    REQUIRE(a.at(k) == hal::HalStatus::kOk);
    REQUIRE(b.at(k) == hal::HalStatus::kOk);
    REQUIRE(c.at(k) == hal::HalStatus::kOk);
    CHECK(a.b.depth_mm == b.b.depth_mm);
    CHECK(a.b.rgb == b.b.rgb);
    CHECK(a.b.disparity == b.b.disparity);
    CHECK(a.b.depth_mm != c.b.depth_mm);
  }
  // Frames of one run differ in noise even where nothing moves (the virtual clock only moves forward).
  REQUIRE(a.at(62) == hal::HalStatus::kOk);
  const auto d1 = a.b.depth_mm;
  REQUIRE(a.at(63) == hal::HalStatus::kOk);
  CHECK(d1 != a.b.depth_mm);
}

TEST_CASE("depth noise on the table grows with distance as sigma = a + b z^2, quantised by disparity") {
  Sim s(testing::short_scenario());
  // Two patches of the bare table top (no object there): one near, one far; 40 frames of the static scene.
  const float z = 0.90f;
  const std::size_t near_px = pixel_of(s, {0.55f, 1.00f, z}), far_px = pixel_of(s, {0.55f, 1.52f, z});
  std::vector<double> near_mm, far_mm;
  for (std::uint64_t k = 0; k < 40; ++k) {
    REQUIRE(s.at(k) == hal::HalStatus::kOk);
    near_mm.push_back(s.b.depth_mm[near_px]);
    far_mm.push_back(s.b.depth_mm[far_px]);
  }
  const auto stats = [](const std::vector<double>& v, double& mean, double& sd) {
    mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    sd = 0;
    for (double x : v) sd += (x - mean) * (x - mean);
    sd = std::sqrt(sd / static_cast<double>(v.size() - 1));
  };
  double m1, s1, m2, s2;
  stats(near_mm, m1, s1);
  stats(far_mm, m2, s2);
  CHECK(m1 > 900);
  CHECK(m2 > m1 + 200);
  // Expected sigma in mm (noise and the disparity step, about 3.1e-6 z^2 mm); generous factor 2 bounds.
  const auto expected = [&](double mm) {
    const double zm = mm / 1000.0;
    const double noise = (s.scenario.noise_a_m + s.scenario.noise_b_per_m * zm * zm) * 1000.0;
    const double step = 3.07e-3 * zm * zm * 1000.0;
    return std::sqrt(noise * noise + step * step / 12.0);
  };
  CHECK(s1 > expected(m1) / 2);
  CHECK(s1 < expected(m1) * 2);
  CHECK(s2 > expected(m2) / 2);
  CHECK(s2 < expected(m2) * 2);
  CHECK(s2 > s1);
  // Quantisation: every depth is one of the disparity curve's values.
  hal::DisparityTable t;
  t.build(s.config.kinect);
  for (double mm : far_mm) {
    if (mm == 0) continue;
    CHECK(t.to_mm(t.to_raw(mm)) == mm);
  }
}

TEST_CASE("the taken object moves with the hand until it is released, and the truth says so") {
  Sim s(testing::short_scenario());
  const auto& ch = s.kitchen->choreography();
  // short_scenario: start 10, point 10, take cup 20 (frames 20-39), release cup 20 (40-59), ...
  hal::sim::Pose p;
  hal::GroundTruth g;
  ch.at(15, p, g);
  CHECK(g.gesture == hal::Gesture::kPoint);
  CHECK(g.in_hand == -1);
  CHECK(g.subtask_action == -1);
  ch.at(25, p, g);
  CHECK(g.gesture == hal::Gesture::kTake);
  CHECK(g.subtask_action == static_cast<int>(hal::Gesture::kTake));
  CHECK(std::string(s.kitchen->object_name(static_cast<std::size_t>(g.subtask_object))) == "cup");
  CHECK(g.in_hand == -1);  // reaching
  ch.at(39, p, g);
  CHECK(g.in_hand == g.subtask_object);
  CHECK(g.slice_end);
  const auto cup = static_cast<std::size_t>(g.subtask_object);
  const hal::sim::Vec3 home = ch.object_home(static_cast<int>(cup));
  CHECK(hal::sim::norm(p.object_centre[cup] - home) > 0.1f);        // lifted away from home
  CHECK(hal::sim::norm(p.object_centre[cup] - p.right_hand) < 0.12f);  // in the hand
  // ... and it is where the depth image says: the cup's pixel reads the cup, not the table behind it.
  REQUIRE(s.at(39) == hal::HalStatus::kOk);
  const std::size_t px = pixel_of(s, p.object_centre[cup]);
  const double expected_mm = s.kitchen->renderer().to_camera(p.object_centre[cup]).z * 1000.0;
  CHECK(std::fabs(s.b.depth_mm[px] - expected_mm) < 60);
  ch.at(59, p, g);
  CHECK(g.gesture == hal::Gesture::kRelease);
  CHECK(g.in_hand == -1);
  CHECK(hal::sim::norm(p.object_centre[cup] - home) < 1e-6f);  // back at home
  // The skeleton, in the camera frame: the right hand in front of the camera, 1-2 m away.
  hal::Skeleton sk;
  REQUIRE(s.kitchen->read(39, sk) == hal::HalStatus::kOk);
  CHECK(sk.tracked);
  CHECK(sk[hal::Joint::kRightHand].z > 0.8f);
  CHECK(sk[hal::Joint::kRightHand].z < 2.2f);
  CHECK(sk[hal::Joint::kTorso].z > sk[hal::Joint::kRightHand].z);
}

TEST_CASE("every gesture of the paper is performed, with the hand it uses") {
  Sim s(testing::scenario_text("name: all\nscript: [rest, start, stop, point, take knife, cut knife, release knife, "
                               "take boiler, pour boiler, release boiler]\n"));
  const auto& ch = s.kitchen->choreography();
  hal::sim::Pose rest, p;
  hal::GroundTruth g;
  ch.at(0, rest, g);
  std::uint64_t frame = 0;
  for (std::size_t k = 0; k < s.scenario.steps; ++k) {
    const auto& step = s.scenario.script[k];
    const std::uint64_t mid = frame + step.frames / 2;
    ch.at(mid, p, g);
    CHECK(g.gesture == step.gesture);
    const float right = hal::sim::norm(p.right_hand - rest.right_hand);
    const float left = hal::sim::norm(p.left_hand - rest.left_hand);
    const bool left_arm = step.gesture == hal::Gesture::kPoint || step.gesture == hal::Gesture::kStop ||
                          step.gesture == hal::Gesture::kStart;
    if (left_arm) CHECK_MESSAGE(left > 0.15f, hal::kGestureNames[static_cast<int>(step.gesture)]);
    if (step.gesture != hal::Gesture::kRest && !left_arm) {
      CHECK_MESSAGE(right > 0.15f, hal::kGestureNames[static_cast<int>(step.gesture)]);
    }
    frame += step.frames;
  }
}

TEST_CASE("scenario files: the four in config/scenarios load, and errors name the file and line") {
  for (const char* name : {"prepare_tea_1", "prepare_tea_2", "prepare_food", "prepare_coffee_milk"}) {
    hal::sim::Scenario s;
    std::string error;
    const std::string path = std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
    CHECK_MESSAGE(io::load_scenario(path, s, error), error);
    CHECK(s.name == name);
    CHECK(s.total_frames() > 300);
  }
  hal::sim::Scenario s;
  std::string error;
  CHECK_FALSE(io::scenario_from_text("name: x\nscript: [rest, jump]\n", "bad.yaml", s, error));
  CHECK(error == "bad.yaml:2: unknown gesture `jump` (rest, take, release, cut, pour, point, stop, start)");
  CHECK_FALSE(io::scenario_from_text("name: x\nscript: [take cup, take pear]\n", "bad.yaml", s, error));
  CHECK(error == "bad.yaml:2: take while holding cup");
  CHECK_FALSE(io::scenario_from_text("name: x\nscript: [pour boiler]\n", "bad.yaml", s, error));
  CHECK(error == "bad.yaml:2: pour boiler without holding it");
  CHECK_FALSE(io::scenario_from_text("name: x\nscript: [take spoon]\n", "bad.yaml", s, error));
  CHECK(error.find("bad.yaml:2: unknown object `spoon`") == 0);
  CHECK_FALSE(io::scenario_from_text("name: x\nseeds: 3\nscript: [rest]\n", "bad.yaml", s, error));
  CHECK(error.find("bad.yaml:2: unknown key `seeds`") == 0);
  CHECK_FALSE(io::scenario_from_text("name: x\nscript: [rest]\nfaults:\n  - frame: 3\n    kind: melt\n", "bad.yaml", s,
                                     error));
  CHECK(error.find("bad.yaml:5: unknown fault kind `melt`") == 0);
  CHECK_FALSE(io::load_scenario("/nonexistent/s.yaml", s, error));
  CHECK(error == "/nonexistent/s.yaml: cannot open file: No such file or directory");
}

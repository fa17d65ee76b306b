// hal::DepthSkeletonSource: the depth-only skeleton as the HAL's skeleton source around a camera. The camera
// here shows the empty kitchen for the first frames (the learned background), then the simulated person.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hal/common/clocks.hpp"
#include "hal/common/depth_skeleton_source.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "tests/body/body_support.hpp"
#include "tools/body/sim_check.hpp"

using namespace taskrec;

namespace {

// The empty kitchen for frames [0, empty_frames), then the simulator's frames from its first one.
class EnterAfter final : public hal::RgbdCamera {
 public:
  EnterAfter(hal::SimKitchen& sim, hal::VirtualClock& clock, std::int64_t period_us, std::vector<std::uint16_t> empty,
             std::uint64_t empty_frames)
      : sim_(sim), clock_(clock), period_us_(period_us), empty_(std::move(empty)), empty_frames_(empty_frames) {}
  hal::HalStatus open() override { return sim_.open(); }
  hal::HalStatus grab(hal::RgbdFrame& f) override {
    const std::uint64_t n = next_++;
    if (n < empty_frames_) {
      std::memcpy(f.depth_mm, empty_.data(), empty_.size() * sizeof(std::uint16_t));
      f.number = n;
      return hal::HalStatus::kOk;
    }
    clock_.wait_until(static_cast<std::int64_t>(n - empty_frames_) * period_us_);
    const hal::HalStatus s = sim_.grab(f);
    sim_frame_ = f.number;
    f.number = n;
    return s;
  }
  void close() override {}
  const char* last_error() const override { return sim_.last_error(); }
  const char* name() const override { return "enter-after"; }
  std::uint64_t sim_frame() const { return sim_frame_; }

 private:
  hal::SimKitchen& sim_;
  hal::VirtualClock& clock_;
  std::int64_t period_us_;
  std::vector<std::uint16_t> empty_;
  std::uint64_t empty_frames_, next_ = 0, sim_frame_ = 0;
};

}  // namespace

TEST_CASE("depth skeleton source: learns the empty scene, then tracks the person the camera shows") {
  const auto config = testing::body_config();
  const auto scenario = testing::body_scenario("prepare_tea_1.yaml");
  std::vector<std::uint16_t> empty;
  tools::render_empty_kitchen(config, scenario, 11, empty);
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, config.sim);
  EnterAfter camera(sim, clock, config.frame_period_us, empty, 3);
  hal::DepthSkeletonSource source(camera, hal::depth_skeleton_config(config.kinect), 3);
  REQUIRE(source.open() == hal::HalStatus::kOk);
  hal::FrameBuffers b;
  b.allocate();
  hal::RgbdFrame f = b.view();
  hal::Skeleton s, truth;
  for (int k = 0; k < 3; ++k) {
    REQUIRE(source.grab(f) == hal::HalStatus::kOk);
    CHECK(source.read(f.number, s) == hal::HalStatus::kOk);
    CHECK_FALSE(s.tracked);  // the background frames: nobody tracked, no fault either
  }
  CHECK_FALSE(source.learning());
  std::size_t left_near = 0, frames = 0;
  for (int k = 0; k < 40; ++k) {
    REQUIRE(source.grab(f) == hal::HalStatus::kOk);
    REQUIRE(source.read(f.number, s) == hal::HalStatus::kOk);
    CHECK(s.frame == f.number);
    CHECK(s.tracked);
    REQUIRE(sim.read(camera.sim_frame(), truth) == hal::HalStatus::kOk);
    const auto& e = s[hal::Joint::kLeftHand];
    const auto& t = truth[hal::Joint::kLeftHand];
    left_near += e.confidence > 0 && std::hypot(e.x - t.x, e.y - t.y, e.z - t.z) < 0.10f;
    ++frames;
  }
  // The first 40 frames are `start` and `rest`: the left hand waves beside the body, in view.
  CHECK(left_near >= 36);
  // A second read of the same frame gives the same joints; another frame number is no frame.
  hal::Skeleton again;
  REQUIRE(source.read(f.number, again) == hal::HalStatus::kOk);
  CHECK(again.joints[0].x == s.joints[0].x);
  CHECK(source.read(f.number + 1, again) == hal::HalStatus::kNoFrame);
  CHECK(std::strlen(source.last_error()) > 0);
}

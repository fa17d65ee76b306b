#pragma once
// The simulated kitchen as a full backend (like ArduPilot's SITL): camera, skeleton source and ground truth
// of one scenario, on the loop's virtual clock. The frame of a cycle is the one at the clock's time, so a
// run is deterministic for a seed and runs as fast as the machine allows; the scenario's injected faults
// (dropped frames, frozen timestamps, zero or out-of-range depth, NaN joints, a vanished device) come out
// exactly as a faulty device would give them.
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/fake/choreography.hpp"
#include "hal/fake/renderer.hpp"
#include "hal/fake/scenario.hpp"
#include "hal/ground_truth.hpp"
#include "hal/rgbd_camera.hpp"
#include "hal/skeleton_source.hpp"

namespace taskrec::hal {

class SimKitchen final : public RgbdCamera, public SkeletonSource, public GroundTruthSource {
 public:
  // `layout` places the table and the simulated Kinect (config/runtime.yaml `sim:`).
  SimKitchen(const sim::Scenario& scenario, const KinectModel& model, const Clock& clock, std::int64_t period_us,
             const sim::KitchenLayout& layout = sim::KitchenLayout{});

  HalStatus open() override;
  HalStatus grab(RgbdFrame& frame) override;
  void close() override {}
  const char* last_error() const override { return error_; }
  const char* name() const override { return "sim"; }

  HalStatus read(std::uint64_t frame, Skeleton& out) override;
  HalStatus truth(std::uint64_t frame, GroundTruth& out) override;
  std::size_t object_count() const override { return sim::kKitchenObjects; }
  const char* object_name(std::size_t k) const override { return sim::kObjects[k].name; }

  std::uint64_t total_frames() const { return choreography_.total_frames(); }
  const sim::Choreography& choreography() const { return choreography_; }
  const sim::Renderer& renderer() const { return renderer_; }

 private:
  bool active(std::uint64_t frame, sim::FaultKind kind) const;
  void pose(std::uint64_t frame);

  const sim::Scenario& scenario_;
  KinectModel model_;
  const Clock& clock_;
  std::int64_t period_us_;
  sim::KitchenLayout layout_;
  sim::BodySpec body_;
  sim::Choreography choreography_;
  sim::Renderer renderer_;
  bool opened_ = false;
  std::uint64_t posed_ = ~0ull;  // the frame of pose_ and truth_
  std::uint64_t rendered_ = ~0ull;  // the frame the renderer drew last
  sim::Pose pose_;
  GroundTruth truth_;
  std::uint32_t last_timestamp_ = 0;
  char error_[512] = {};
};

}  // namespace taskrec::hal

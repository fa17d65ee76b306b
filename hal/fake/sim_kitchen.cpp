#include "hal/fake/sim_kitchen.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace taskrec::hal {

SimKitchen::SimKitchen(const sim::Scenario& scenario, const KinectModel& model, const Clock& clock,
                       std::int64_t period_us, const sim::KitchenLayout& layout)
    : scenario_(scenario), model_(model), clock_(clock), period_us_(period_us), layout_(layout) {}

HalStatus SimKitchen::open() {
  if (scenario_.steps == 0) {
    std::snprintf(error_, sizeof error_, "sim: scenario `%s` has an empty script", scenario_.name.c_str());
    return HalStatus::kInvalidArgument;
  }
  choreography_.init(scenario_, layout_, body_);
  renderer_.init(model_, layout_, body_, scenario_);
  opened_ = true;
  posed_ = ~0ull;
  rendered_ = ~0ull;
  return HalStatus::kOk;
}

bool SimKitchen::active(std::uint64_t frame, sim::FaultKind kind) const {
  for (std::size_t k = 0; k < scenario_.faults; ++k) {
    const auto& f = scenario_.fault[k];
    if (f.kind == kind && frame >= f.frame && frame < f.frame + f.frames) return true;
  }
  return false;
}

void SimKitchen::pose(std::uint64_t frame) {
  if (posed_ == frame) return;
  choreography_.at(frame, pose_, truth_);
  posed_ = frame;
}

HalStatus SimKitchen::grab(RgbdFrame& frame) {
  if (!opened_) {
    std::snprintf(error_, sizeof error_, "sim: grab() before open()");
    return HalStatus::kInvalidArgument;
  }
  const std::int64_t now = clock_.now_us();
  const auto number = static_cast<std::uint64_t>((now + period_us_ / 2) / period_us_);
  if (number >= choreography_.total_frames()) {
    std::snprintf(error_, sizeof error_, "sim: scenario `%s` ended after %llu frames", scenario_.name.c_str(),
                  static_cast<unsigned long long>(choreography_.total_frames()));
    return HalStatus::kEndOfStream;
  }
  if (active(number, sim::FaultKind::kVanish)) {
    std::snprintf(error_, sizeof error_, "sim: the device vanished at frame %llu (injected fault)",
                  static_cast<unsigned long long>(number));
    return HalStatus::kDeviceLost;
  }
  if (active(number, sim::FaultKind::kDrop)) {
    std::snprintf(error_, sizeof error_, "sim: frame %llu did not arrive (injected drop)",
                  static_cast<unsigned long long>(number));
    return HalStatus::kNoFrame;
  }
  pose(number);
  frame.out_of_range = renderer_.render(pose_, number, frame);
  rendered_ = number;
  if (active(number, sim::FaultKind::kZeroDepth)) {
    std::memset(frame.depth_mm, 0, kPixels * sizeof(std::uint16_t));
    for (std::size_t k = 0; k < kPixels; ++k) frame.disparity[k] = kInvalidDisparity;
  }
  if (active(number, sim::FaultKind::kOutOfRange)) {
    // A band of 12-bit garbage, as a corrupted USB transfer gives.
    for (std::size_t k = kPixels / 2; k < kPixels / 2 + 16 * kWidth; ++k) {
      frame.disparity[k] = 4095;
      frame.depth_mm[k] = 0;
    }
    frame.out_of_range += 16 * kWidth;
  }
  frame.disparity_registered = true;
  frame.has_rgb = true;
  frame.time_us = static_cast<std::int64_t>(number) * period_us_;
  frame.number = number;
  // The device counter: microseconds, wrapping at 2^32 like the Kinect's.
  const auto ts = static_cast<std::uint32_t>(static_cast<std::uint64_t>(frame.time_us) & 0xffffffffu);
  frame.device_timestamp = active(number, sim::FaultKind::kFreezeTimestamp) ? last_timestamp_ : ts;
  last_timestamp_ = frame.device_timestamp;
  return HalStatus::kOk;
}

HalStatus SimKitchen::read(std::uint64_t frame, Skeleton& out) {
  if (!opened_ || frame >= choreography_.total_frames()) {
    std::snprintf(error_, sizeof error_, "sim: no skeleton for frame %llu", static_cast<unsigned long long>(frame));
    return HalStatus::kNoFrame;
  }
  pose(frame);
  const sim::Vec3 w[kJoints] = {pose_.right_hand, pose_.left_hand, pose_.right_elbow, pose_.left_elbow,
                                pose_.torso};
  const bool nan = active(frame, sim::FaultKind::kNanSkeleton);
  for (std::size_t j = 0; j < kJoints; ++j) {
    const sim::Vec3 c = renderer_.to_camera(w[j]);
    auto& o = out.joints[j];
    o.x = nan ? std::numeric_limits<float>::quiet_NaN() : c.x;
    o.y = nan ? std::numeric_limits<float>::quiet_NaN() : c.y;
    o.z = nan ? std::numeric_limits<float>::quiet_NaN() : c.z;
    o.confidence = 1.0f;
  }
  out.frame = frame;
  out.time_us = static_cast<std::int64_t>(frame) * period_us_;
  out.tracked = true;
  return HalStatus::kOk;
}

HalStatus SimKitchen::truth(std::uint64_t frame, GroundTruth& out) {
  if (!opened_ || frame >= choreography_.total_frames()) {
    std::snprintf(error_, sizeof error_, "sim: no ground truth for frame %llu",
                  static_cast<unsigned long long>(frame));
    return HalStatus::kNoFrame;
  }
  pose(frame);
  out = truth_;
  // Views exist only for the frame the renderer drew last (the loop asks for the truth of the frame it grabbed).
  if (frame == rendered_) renderer_.object_views(pose_.held, out);
  return HalStatus::kOk;
}

}  // namespace taskrec::hal

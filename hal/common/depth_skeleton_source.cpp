#include "hal/common/depth_skeleton_source.hpp"

#include <cstdio>

namespace taskrec::hal {

body::DepthSkeletonConfig depth_skeleton_config(const KinectModel& model) {
  body::DepthSkeletonConfig c;
  c.fx = static_cast<float>(model.rgb.fx);
  c.fy = static_cast<float>(model.rgb.fy);
  c.cx = static_cast<float>(model.rgb.cx);
  c.cy = static_cast<float>(model.rgb.cy);
  c.min_depth_m = static_cast<float>(model.min_depth_mm / 1000.0);
  return c;
}

DepthSkeletonSource::DepthSkeletonSource(RgbdCamera& camera, const body::DepthSkeletonConfig& config,
                                         std::size_t background_frames)
    : camera_(camera), config_(config), background_frames_(background_frames) {}

HalStatus DepthSkeletonSource::open() {
  if (tracker_.configure(config_, kWidth, kHeight) != body::BodyStatus::kOk) {
    std::snprintf(error_, sizeof error_, "depth skeleton: a setting is out of its range (step %zu, extrema %zu)",
                  config_.step, config_.extrema);
    return HalStatus::kInvalidArgument;
  }
  learned_ = 0;
  have_frame_ = false;
  const HalStatus s = camera_.open();
  if (s != HalStatus::kOk) std::snprintf(error_, sizeof error_, "%s", camera_.last_error());
  return s;
}

HalStatus DepthSkeletonSource::grab(RgbdFrame& frame) {
  const HalStatus s = camera_.grab(frame);
  if (s != HalStatus::kOk) {
    std::snprintf(error_, sizeof error_, "%s", camera_.last_error());
    have_frame_ = false;
    return s;
  }
  depth_ = frame.depth_mm;
  number_ = frame.number;
  time_us_ = frame.time_us;
  have_frame_ = true;
  tracked_frame_ = false;
  learning_frame_ = learning();
  if (learning_frame_) {
    tracker_.learn_background(frame.depth_mm, kWidth, kHeight);
    ++learned_;
  }
  return s;
}

HalStatus DepthSkeletonSource::read(std::uint64_t frame, Skeleton& out) {
  if (!have_frame_ || frame != number_) {
    std::snprintf(error_, sizeof error_, "depth skeleton: frame %llu is not the last grabbed one",
                  static_cast<unsigned long long>(frame));
    return HalStatus::kNoFrame;
  }
  if (!tracked_frame_) {
    skeleton_ = Skeleton{};
    skeleton_.frame = number_;
    skeleton_.time_us = time_us_;
    if (learning_frame_) {
      // A frame of the empty scene, learned as background: nobody is tracked on it.
      status_ = body::BodyStatus::kNoPerson;
    } else {
      body::Skeleton b;
      status_ = tracker_.track(depth_, kWidth, kHeight, b);
      skeleton_.tracked = b.tracked;
      for (std::size_t j = 0; j < kJoints; ++j) {
        skeleton_.joints[j].x = b.joints[j].x;
        skeleton_.joints[j].y = b.joints[j].y;
        skeleton_.joints[j].z = b.joints[j].z;
        skeleton_.joints[j].confidence = b.joints[j].confidence;
      }
    }
    tracked_frame_ = true;
  }
  out = skeleton_;
  return HalStatus::kOk;
}

}  // namespace taskrec::hal

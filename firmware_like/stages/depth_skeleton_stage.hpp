#pragma once
// depth_skeleton: the upper-body joints found in the depth alone (algo/body/depth_skeleton.hpp), for a
// backend without a skeleton source (a Kinect v1 through libfreenect: HalSet::skeleton_from_depth). It runs
// on the person camera's frame when there is one, else on the table camera's. The first
// `background_frames` frames are learned as the empty scene's background (the person must be out of view
// while they are taken): nobody is tracked on them, and that is no fault. The joints go to `skeleton`, which
// checks them and brings them into the table camera's frame, as it does a HAL source's.
#include <cstddef>
#include <string>

#include "algo/body/depth_skeleton.hpp"
#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"
#include "hal/common/kinect_model.hpp"

namespace taskrec::loop {

// The tracker's defaults with the colour camera's intrinsics (depth_mm is registered to it).
inline body::DepthSkeletonConfig depth_skeleton_config(const hal::KinectModel& model) {
  body::DepthSkeletonConfig c;
  c.fx = static_cast<float>(model.rgb.fx);
  c.fy = static_cast<float>(model.rgb.fy);
  c.cx = static_cast<float>(model.rgb.cx);
  c.cy = static_cast<float>(model.rgb.cy);
  c.min_depth_m = static_cast<float>(model.min_depth_mm / 1000.0);
  return c;
}

class DepthSkeletonStage final : public Stage {
 public:
  // Configures the tracker (allocates its graph) with the configuration's intrinsics and
  // `background_frames`. false with `error` for a setting out of its range.
  bool init(const StageContext& ctx, std::string& error);
  void run(CycleData& c) override;

  bool learning() const { return learned_ < background_frames_; }
  body::BodyStatus last_status() const { return status_; }
  const body::DepthSkeleton& tracker() const { return tracker_; }

 private:
  StageContext ctx_;
  std::size_t background_frames_ = 0, learned_ = 0;
  body::DepthSkeleton tracker_;
  body::BodyStatus status_ = body::BodyStatus::kNoDepth;
};

}  // namespace taskrec::loop

#pragma once
// The depth-only skeleton as a HAL skeleton source, for a backend without one (libfreenect). It wraps the
// camera: grab() goes to the camera and keeps the frame; read() of that frame's number runs
// body::DepthSkeleton on its depth and converts the joints. The first `background_frames` frames are learned
// as the empty scene's background (the person must be out of view while they are taken), then tracking
// starts. The loop uses it as both camera and skeleton source:
//   hal::DepthSkeletonSource body(*kinect, hal::depth_skeleton_config(config.kinect), 30);
//   set.camera = &body;  set.skeleton = &body;
// No person in view is no fault: read() returns kOk with `tracked` false and every confidence 0.
#include <cstddef>
#include <cstdint>

#include "algo/body/depth_skeleton.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/rgbd_camera.hpp"
#include "hal/skeleton_source.hpp"

namespace taskrec::hal {

// The tracker's defaults with the colour camera's intrinsics (depth_mm is registered to it).
body::DepthSkeletonConfig depth_skeleton_config(const KinectModel& model);

class DepthSkeletonSource final : public RgbdCamera, public SkeletonSource {
 public:
  DepthSkeletonSource(RgbdCamera& camera, const body::DepthSkeletonConfig& config, std::size_t background_frames);

  // Configures the tracker (allocates its graph) and opens the camera.
  HalStatus open() override;
  HalStatus grab(RgbdFrame& frame) override;
  void close() override { camera_.close(); }
  const char* last_error() const override { return error_; }
  const char* name() const override { return camera_.name(); }

  HalStatus read(std::uint64_t frame, Skeleton& out) override;

  bool learning() const { return learned_ < background_frames_; }
  body::BodyStatus last_status() const { return status_; }
  const body::DepthSkeleton& tracker() const { return tracker_; }

 private:
  RgbdCamera& camera_;
  body::DepthSkeletonConfig config_;
  std::size_t background_frames_ = 0, learned_ = 0;
  body::DepthSkeleton tracker_;
  const std::uint16_t* depth_ = nullptr;  // the last grabbed frame's depth (the loop's buffer)
  std::uint64_t number_ = 0;
  std::int64_t time_us_ = 0;
  bool have_frame_ = false, tracked_frame_ = false, learning_frame_ = false;
  Skeleton skeleton_;  // the last frame's, returned again to a second read() of the same frame
  body::BodyStatus status_ = body::BodyStatus::kNoDepth;
  char error_[512] = {};
};

}  // namespace taskrec::hal

#include "firmware_like/stages/depth_skeleton_stage.hpp"

#include <cstdio>
#include <string>

namespace taskrec::loop {

bool DepthSkeletonStage::init(const StageContext& ctx, std::string& error) {
  ctx_ = ctx;
  background_frames_ = ctx.config->background_frames;
  learned_ = 0;
  const body::DepthSkeletonConfig config = depth_skeleton_config(ctx.config->kinect);
  if (tracker_.configure(config, hal::kWidth, hal::kHeight) != body::BodyStatus::kOk) {
    char m[160];
    std::snprintf(m, sizeof m, "depth skeleton: a setting is out of its range (step %zu, extrema %zu)", config.step,
                  config.extrema);
    error = std::string(ctx.config->path).append(": ").append(m);
    return false;
  }
  return true;
}

void DepthSkeletonStage::run(CycleData& c) {
  const bool person = ctx_.hal->person_camera != nullptr;
  const hal::RgbdFrame& f = person ? c.person_frame : c.frame;
  c.skeleton_found = false;
  if (!(person ? c.person_ok : c.frame_ok)) return;
  hal::Skeleton& s = c.skeleton;
  s = hal::Skeleton{};
  if (learning()) {
    // A frame of the empty scene, learned as background: nobody is tracked on it.
    tracker_.learn_background(f.depth_mm, hal::kWidth, hal::kHeight);
    ++learned_;
    status_ = body::BodyStatus::kNoPerson;
  } else {
    status_ = tracker_.track(f.depth_mm, hal::kWidth, hal::kHeight, s);
  }
  s.frame = f.number;
  s.time_us = f.time_us;
  c.skeleton_found = true;
}

}  // namespace taskrec::loop

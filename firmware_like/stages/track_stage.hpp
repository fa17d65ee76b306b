#pragma once
// track: the particle filter on the object in the right hand, over the frame's points in a cube around it:
// a `tracked` event a frame. The task stage starts it on the object a take took and stops it at the release.
#include <memory>
#include <vector>

#include "algo/objects/tracker.hpp"
#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"

namespace taskrec::loop {

class TrackStage final : public Stage {
 public:
  // false with `error` when the tracker's settings are out of range.
  bool init(const StageContext& ctx, std::string& error);
  void run(CycleData& c) override;
  // Follows scene object `n` from where it is now: its place moved by `shift` (the hand's displacement
  // since the grasp).
  void start(CycleData& c, std::size_t n, Vec3 shift);
  // Ends the track; the object is put down where it was last seen, with the label it has now.
  void stop(CycleData& c);

 private:
  std::size_t gather(const CycleData& c);
  StageContext ctx_;
  std::unique_ptr<objects::Tracker> tracker_;
  std::vector<float> points_;  // the tracker's window of the frame, or the object's shape at its start
  std::uint32_t lost_frames_ = 0;
};

}  // namespace taskrec::loop

#pragma once
// A source of upper-body joints: the simulator's ground truth or a recorded skeleton stream. (With a
// Kinect through libfreenect, which has no skeleton, the loop's depth_skeleton stage finds it in the depth.)
#include "hal/frame.hpp"
#include "hal/status.hpp"

namespace taskrec::hal {

class SkeletonSource {
 public:
  virtual ~SkeletonSource() = default;
  // The skeleton of frame number `frame` (RgbdFrame::number). kNoFrame: none for this frame.
  virtual HalStatus read(std::uint64_t frame, Skeleton& out) = 0;
  virtual const char* last_error() const = 0;
};

}  // namespace taskrec::hal

#pragma once
// A source of upper-body joints: the simulator's ground truth, a recorded skeleton stream, and later
// (issue 5) MSRC-12 files and the depth-only tracker for the libfreenect backend, which has no skeleton.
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

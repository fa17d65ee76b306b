#pragma once
// An RGB-D camera: the Kinect through libfreenect (hal/freenect), the simulated kitchen (hal/fake) or a
// recording (hal/replay). The loop owns the buffers; grab() writes one frame into them.
#include "hal/frame.hpp"
#include "hal/status.hpp"

namespace taskrec::hal {

class RgbdCamera {
 public:
  virtual ~RgbdCamera() = default;
  // Opens the device or recording and allocates what the backend needs. Called once, before the loop's
  // start(); the only call that may allocate. A failure is reported, and grab() then retries (a device that
  // is plugged in later) or reports the same fault.
  virtual HalStatus open() = 0;
  // Waits for the next frame (at most one frame period plus the backend's timeout) and writes it into
  // `frame`'s buffers. kOk fills every field; any other status leaves the buffers' content unspecified.
  virtual HalStatus grab(RgbdFrame& frame) = 0;
  virtual void close() = 0;
  // The message of the last status other than kOk: names the device or file and what was wrong.
  virtual const char* last_error() const = 0;
  virtual const char* name() const = 0;
};

}  // namespace taskrec::hal

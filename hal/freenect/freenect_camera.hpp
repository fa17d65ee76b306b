#pragma once
// The real Kinect v1 through libfreenect. It asks for FREENECT_DEPTH_11BIT and FREENECT_VIDEO_RGB at
// 640x480 and hands libfreenect the caller's buffers (freenect_set_depth_buffer / _video_buffer), so the
// driver writes each frame straight into them; the 11-bit disparity is then converted to millimetres and
// registered to the colour image with the constants of config/runtime.yaml (Debian's libfreenect 0.5.3
// and its fakenect give no registered or millimetre modes without device.json).
// No device, a device that vanishes (libfreenect's event pump fails) or a stream that stalls: a status and
// a message, and reconnection attempts every `reconnect_every` grabs; the loop goes on.
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/rgbd_camera.hpp"

struct _freenect_context;
struct _freenect_device;

namespace taskrec::hal {

struct FreenectSettings {
  int device_index = 0;
  std::uint32_t reconnect_every = 30;  // grabs between reconnection attempts
  std::int64_t timeout_us = 100000;    // a grab waits at most this long for a frame
};

class FreenectCamera final : public RgbdCamera {
 public:
  FreenectCamera(const KinectModel& model, const FreenectSettings& settings, const Clock& clock);
  ~FreenectCamera() override;
  FreenectCamera(const FreenectCamera&) = delete;
  FreenectCamera& operator=(const FreenectCamera&) = delete;

  HalStatus open() override;
  HalStatus grab(RgbdFrame& frame) override;
  void close() override;
  const char* last_error() const override { return error_; }
  const char* name() const override { return "kinect"; }

  // Connection attempts, the first open() included.
  std::uint64_t reconnect_attempts() const { return reconnects_; }
  bool connected() const { return device_ != nullptr; }

  // libfreenect's callbacks (public for the C trampolines).
  void on_depth(void* data, std::uint32_t timestamp);
  void on_video(void* data, std::uint32_t timestamp);

 private:
  HalStatus connect();
  void disconnect();
  void bind(RgbdFrame& frame);

  KinectModel model_;
  DisparityTable table_;
  FreenectSettings settings_;
  const Clock& clock_;
  _freenect_context* context_ = nullptr;
  _freenect_device* device_ = nullptr;
  void* bound_depth_ = nullptr;
  void* bound_video_ = nullptr;
  bool depth_ready_ = false, video_ready_ = false;
  std::uint32_t depth_ts_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t grabs_since_lost_ = 0;
  std::uint64_t reconnects_ = 0;
  char error_[512] = {};
};

}  // namespace taskrec::hal

#include "hal/freenect/freenect_camera.hpp"

#include <libfreenect.h>
#include <sys/time.h>

#include <cstdio>
#include <cstring>

namespace taskrec::hal {

namespace {

void depth_trampoline(freenect_device* dev, void* data, uint32_t timestamp) {
  static_cast<FreenectCamera*>(freenect_get_user(dev))->on_depth(data, timestamp);
}
void video_trampoline(freenect_device* dev, void* data, uint32_t timestamp) {
  static_cast<FreenectCamera*>(freenect_get_user(dev))->on_video(data, timestamp);
}

}  // namespace

FreenectCamera::FreenectCamera(const KinectModel& model, const FreenectSettings& settings, const Clock& clock)
    : model_(model), settings_(settings), clock_(clock) {
  table_.build(model_);
}

FreenectCamera::~FreenectCamera() { close(); }

void FreenectCamera::on_depth(void* data, std::uint32_t timestamp) {
  // With our buffer bound, libfreenect wrote the frame into it; otherwise copy from its own buffer.
  if (bound_depth_ && data != bound_depth_) std::memcpy(bound_depth_, data, kPixels * 2);
  depth_ready_ = true;
  depth_ts_ = timestamp;
}

void FreenectCamera::on_video(void* data, std::uint32_t) {
  if (bound_video_ && data != bound_video_) std::memcpy(bound_video_, data, kPixels * 3);
  video_ready_ = true;
}

HalStatus FreenectCamera::connect() {
  ++reconnects_;
  if (freenect_init(&context_, nullptr) < 0) {
    context_ = nullptr;
    std::snprintf(error_, sizeof error_, "libfreenect: freenect_init failed (no USB access?)");
    return HalStatus::kDeviceLost;
  }
  freenect_set_log_level(context_, FREENECT_LOG_ERROR);
  freenect_select_subdevices(context_, FREENECT_DEVICE_CAMERA);
  const int n = freenect_num_devices(context_);
  if (settings_.device_index >= n) {
    std::snprintf(error_, sizeof error_,
                  "libfreenect: no Kinect at device index %d (%d found); check the USB cable and "
                  "freenect.device_index in the config",
                  settings_.device_index, n < 0 ? 0 : n);
    disconnect();
    return HalStatus::kDeviceLost;
  }
  if (freenect_open_device(context_, &device_, settings_.device_index) < 0) {
    device_ = nullptr;
    std::snprintf(error_, sizeof error_, "libfreenect: cannot open Kinect %d (in use, or no permission)",
                  settings_.device_index);
    disconnect();
    return HalStatus::kDeviceLost;
  }
  freenect_set_user(device_, this);
  freenect_set_depth_callback(device_, depth_trampoline);
  freenect_set_video_callback(device_, video_trampoline);
  if (freenect_set_depth_mode(device_, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT)) <
          0 ||
      freenect_set_video_mode(device_, freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB)) < 0) {
    std::snprintf(error_, sizeof error_, "libfreenect: Kinect %d refused 640x480 11-bit depth / RGB modes",
                  settings_.device_index);
    disconnect();
    return HalStatus::kDeviceLost;
  }
  bound_depth_ = bound_video_ = nullptr;
  if (freenect_start_depth(device_) < 0 || freenect_start_video(device_) < 0) {
    std::snprintf(error_, sizeof error_, "libfreenect: Kinect %d would not start streaming", settings_.device_index);
    disconnect();
    return HalStatus::kDeviceLost;
  }
  grabs_since_lost_ = 0;
  return HalStatus::kOk;
}

void FreenectCamera::disconnect() {
  if (device_) {
    freenect_stop_depth(device_);
    freenect_stop_video(device_);
    freenect_close_device(device_);
    device_ = nullptr;
  }
  if (context_) {
    freenect_shutdown(context_);
    context_ = nullptr;
  }
  bound_depth_ = bound_video_ = nullptr;
}

HalStatus FreenectCamera::open() { return connect(); }

void FreenectCamera::close() { disconnect(); }

void FreenectCamera::bind(RgbdFrame& frame) {
  // The caller's buffers are the same every cycle (allocated at init), so this binds once per connection.
  if (bound_depth_ != frame.disparity) {
    freenect_set_depth_buffer(device_, frame.disparity);
    bound_depth_ = frame.disparity;
  }
  if (bound_video_ != frame.rgb) {
    freenect_set_video_buffer(device_, frame.rgb);
    bound_video_ = frame.rgb;
  }
}

HalStatus FreenectCamera::grab(RgbdFrame& frame) {
  if (!device_) {
    // Lost: try again every reconnect_every grabs, and say so.
    if (++grabs_since_lost_ < settings_.reconnect_every) return HalStatus::kDeviceLost;
    grabs_since_lost_ = 0;
    if (connect() != HalStatus::kOk) return HalStatus::kDeviceLost;
  }
  bind(frame);
  depth_ready_ = video_ready_ = false;
  const std::int64_t deadline = clock_.now_us() + settings_.timeout_us;
  // libfreenect delivers one transfer per event; a frame is complete with its depth and its colour image.
  for (int events = 0; !(depth_ready_ && video_ready_); ++events) {
    timeval tv{0, 10000};
    const int r = freenect_process_events_timeout(context_, &tv);
    if (r < 0) {
      std::snprintf(error_, sizeof error_,
                    "libfreenect: Kinect %d lost (freenect_process_events returned %d); reconnecting every %u grabs",
                    settings_.device_index, r, settings_.reconnect_every);
      disconnect();
      grabs_since_lost_ = 0;
      return HalStatus::kDeviceLost;
    }
    if (clock_.now_us() > deadline || events > 64) {
      if (depth_ready_) break;  // depth without colour: delivered, has_rgb = false
      std::snprintf(error_, sizeof error_, "libfreenect: Kinect %d sent no depth frame within %lld us",
                    settings_.device_index, static_cast<long long>(settings_.timeout_us));
      return HalStatus::kNoFrame;
    }
  }
  frame.out_of_range = register_depth(model_, table_, frame.disparity, frame.depth_mm);
  frame.disparity_registered = false;
  frame.has_rgb = video_ready_;
  if (!video_ready_) std::memset(frame.rgb, 0, kPixels * 3);
  frame.device_timestamp = depth_ts_;
  frame.time_us = clock_.now_us();
  frame.number = frames_++;
  return HalStatus::kOk;
}

}  // namespace taskrec::hal

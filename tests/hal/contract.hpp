#pragma once
// The HAL contract, one suite for every camera backend (F Prime: the same tests against the real and the
// fake implementation): frames land in the caller's buffers (the same buffers every time, every byte
// written), 640x480 millimetres within the sensor's range, times and frame numbers increasing, and after
// the last frame a status that is not kOk, every time, without blocking.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/rgbd_camera.hpp"

namespace taskrec::testing {

struct ContractExpectations {
  std::size_t frames = 0;              // frames the backend must deliver before its end
  hal::HalStatus end = hal::HalStatus::kEndOfStream;  // what it says after them
  double median_mm_lo = 500, median_mm_hi = 5000;     // where the scene's median depth must be
};

// `advance` moves the backend's clock to the next frame (virtual clocks); may be null.
template <typename Advance>
void check_camera_contract(hal::RgbdCamera& camera, const hal::KinectModel& model, const ContractExpectations& e,
                           Advance&& advance) {
  REQUIRE_MESSAGE(camera.open() == hal::HalStatus::kOk, camera.last_error());
  hal::FrameBuffers buffers;
  buffers.allocate();
  hal::RgbdFrame frame = buffers.view();
  const auto* depth_ptr = frame.depth_mm;
  const auto* rgb_ptr = frame.rgb;
  std::int64_t last_time = -1;
  long long last_number = -1;
  for (std::size_t k = 0; k < e.frames; ++k) {
    advance(k);
    // A sentinel in every byte, to see that the backend writes the whole frame into our buffers.
    std::fill(buffers.depth_mm.begin(), buffers.depth_mm.end(), 0xABCD);
    std::fill(buffers.rgb.begin(), buffers.rgb.end(), 0x5A);
    const hal::HalStatus s = camera.grab(frame);
    REQUIRE_MESSAGE(s == hal::HalStatus::kOk, "frame ", k, ": ", hal::to_string(s), ": ", camera.last_error());
    CHECK(frame.depth_mm == depth_ptr);  // buffers reused, never replaced
    CHECK(frame.rgb == rgb_ptr);
    CHECK(buffers.depth_mm.size() == hal::kPixels);
    std::size_t sentinel = 0, valid = 0, out_of_range = 0;
    std::vector<std::uint16_t> valid_mm;
    valid_mm.reserve(hal::kPixels);
    for (std::uint16_t d : buffers.depth_mm) {
      sentinel += d == 0xABCD;
      if (d != 0) {
        ++valid;
        valid_mm.push_back(d);
        out_of_range += d < model.min_depth_mm - 1 || d > model.max_depth_mm + 1;
      }
    }
    CHECK(sentinel == 0);
    CHECK(out_of_range == 0);  // millimetres, within the sensor's range
    REQUIRE(valid > hal::kPixels / 10);
    std::nth_element(valid_mm.begin(), valid_mm.begin() + static_cast<long>(valid_mm.size() / 2), valid_mm.end());
    const double median = valid_mm[valid_mm.size() / 2];
    CHECK(median >= e.median_mm_lo);
    CHECK(median <= e.median_mm_hi);
    if (frame.has_rgb) {
      std::size_t untouched = static_cast<std::size_t>(std::count(buffers.rgb.begin(), buffers.rgb.end(), 0x5A));
      CHECK(untouched < buffers.rgb.size() / 4);  // a 0x5A byte can be real colour, but not most of them
    }
    CHECK(frame.time_us > last_time);
    CHECK(static_cast<long long>(frame.number) > last_number);
    last_time = frame.time_us;
    last_number = static_cast<long long>(frame.number);
  }
  for (int k = 0; k < 3; ++k) {
    advance(e.frames + static_cast<std::size_t>(k));
    const hal::HalStatus s = camera.grab(frame);
    CHECK_MESSAGE(s == e.end, "after the last frame: ", hal::to_string(s));
    CHECK(std::string(camera.last_error()).size() > 0);
  }
  camera.close();
}

}  // namespace taskrec::testing

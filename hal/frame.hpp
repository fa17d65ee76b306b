#pragma once
// The data that crosses the HAL: an RGB-D frame written into buffers the caller allocated at init(), and a
// skeleton of the paper's five joints. No backend allocates per frame: it writes through these pointers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/geometry/skeleton.hpp"

namespace taskrec::hal {

inline constexpr std::size_t kWidth = capacity::kFrameWidth;
inline constexpr std::size_t kHeight = capacity::kFrameHeight;
inline constexpr std::size_t kPixels = capacity::kFramePixels;
// The Kinect's "no reading" value of 11-bit disparity (FREENECT_DEPTH_11BIT).
inline constexpr std::uint16_t kInvalidDisparity = 2047;

// A view of one frame's buffers; the backend fills every field on kOk.
struct RgbdFrame {
  std::uint16_t* depth_mm = nullptr;   // kPixels, millimetres along the optical axis, registered to the colour
                                       // image; 0 = no reading
  std::uint8_t* rgb = nullptr;         // kPixels * 3, RGB8, row-major
  std::uint16_t* disparity = nullptr;  // kPixels, the raw 11-bit disparity the depth came from (2047 = none);
                                       // recordings store it so that a replay converts the same values
  bool disparity_registered = false;   // true: disparity is already in the colour camera's pixels (simulator)
  bool has_rgb = false;                // false: no colour image arrived with this depth image
  std::uint32_t out_of_range = 0;      // disparity values above 11 bits (outside the sensor's range), read as
                                       // no reading: the loop reports them as a fault
  std::uint32_t device_timestamp = 0;  // the device's own counter (libfreenect's timestamp), wraps at 2^32
  std::int64_t time_us = 0;            // when the frame was taken, on the HAL clock
  std::uint64_t number = 0;            // the backend's frame counter, from 0
};

// The owner of one frame's storage; allocated once, at init().
struct FrameBuffers {
  std::vector<std::uint16_t> depth_mm;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint16_t> disparity;

  void allocate() {
    depth_mm.assign(kPixels, 0);
    rgb.assign(kPixels * 3, 0);
    disparity.assign(kPixels, kInvalidDisparity);
  }
  RgbdFrame view() {
    RgbdFrame f;
    f.depth_mm = depth_mm.data();
    f.rgb = rgb.data();
    f.disparity = disparity.data();
    return f;
  }
};

// The project's one skeleton type (algo/geometry/skeleton.hpp).
using taskrec::Joint;
using taskrec::JointSample;
using taskrec::kJointNames;
using taskrec::kJoints;
using taskrec::Skeleton;

}  // namespace taskrec::hal

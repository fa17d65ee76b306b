#pragma once
// Depth image to points with the pinhole intrinsics: z = depth * metres_per_unit, x = (u - cx) z / fx,
// y = (v - cy) z / fy, in the camera frame (x right, y down, z forward), the convention of PCL's grabbers.
#include <cstddef>
#include <cstdint>

namespace taskrec::objects {

struct Intrinsics {
  float fx = 525.0f;  // focal lengths, pixels (the PrimeSense default)
  float fy = 525.0f;
  float cx = 319.5f;  // principal point, pixels
  float cy = 239.5f;
};

// Writes width * height points, 3 floats each, row-major (an organised cloud); a pixel without a reading
// (depth 0) becomes NaN, as in PCL. Returns the number of valid points. `xyz` holds 3 * width * height floats.
std::size_t depth_to_points(const std::uint16_t* depth, std::size_t width, std::size_t height,
                            const Intrinsics& intrinsics, float metres_per_unit, float* xyz);

}  // namespace taskrec::objects

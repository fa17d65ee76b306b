#include "algo/objects/depth_to_points.hpp"

#include <limits>

namespace taskrec::objects {

std::size_t depth_to_points(const std::uint16_t* depth, std::size_t width, std::size_t height,
                            const Intrinsics& k, float metres_per_unit, float* xyz) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t valid = 0;
  for (std::size_t v = 0; v < height; ++v) {
    const float dv = static_cast<float>(v) - k.cy;
    for (std::size_t u = 0; u < width; ++u) {
      const std::uint16_t d = depth[v * width + u];
      float* p = xyz + 3 * (v * width + u);
      if (d == 0) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      const float z = static_cast<float>(d) * metres_per_unit;
      p[0] = (static_cast<float>(u) - k.cx) * z / k.fx;
      p[1] = dv * z / k.fy;
      p[2] = z;
      ++valid;
    }
  }
  return valid;
}

}  // namespace taskrec::objects

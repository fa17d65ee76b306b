#include "hal/common/kinect_model.hpp"

#include <cmath>

namespace taskrec::hal {

void DisparityTable::build(const KinectModel& model) {
  a_ = model.disparity_a;
  b_ = model.disparity_b;
  min_mm_ = model.min_depth_mm;
  max_mm_ = model.max_depth_mm;
  for (std::size_t raw = 0; raw < kTable; ++raw) {
    const double inv = a_ * static_cast<double>(raw) + b_;
    const double mm = inv > 0 ? 1000.0 / inv : 0.0;
    mm_[raw] = (raw == kInvalidDisparity || mm < min_mm_ || mm > max_mm_) ? 0
                                                                         : static_cast<std::uint16_t>(std::lround(mm));
  }
}

std::uint16_t DisparityTable::to_raw(double mm) const {
  if (!(mm >= min_mm_ && mm <= max_mm_) || a_ == 0) return kInvalidDisparity;
  const double raw = (1000.0 / mm - b_) / a_;
  const long r = std::lround(raw);
  if (r < 0 || r >= static_cast<long>(kInvalidDisparity)) return kInvalidDisparity;
  return static_cast<std::uint16_t>(r);
}

std::uint32_t convert_depth(const DisparityTable& table, const std::uint16_t* disparity, std::uint16_t* out_mm) {
  std::uint32_t out_of_range = 0;
  for (std::size_t k = 0; k < kPixels; ++k) {
    out_of_range += disparity[k] > kInvalidDisparity;
    out_mm[k] = table.to_mm(disparity[k]);
  }
  return out_of_range;
}

std::uint32_t register_depth(const KinectModel& m, const DisparityTable& table, const std::uint16_t* disparity,
                             std::uint16_t* out_mm) {
  std::uint32_t out_of_range = 0;
  for (std::size_t k = 0; k < kPixels; ++k) {
    out_mm[k] = 0;
    out_of_range += disparity[k] > kInvalidDisparity;
  }
  const auto& R = m.rotation;
  const double tx = m.translation[0] * 1000.0, ty = m.translation[1] * 1000.0, tz = m.translation[2] * 1000.0;
  for (std::size_t v = 0; v < kHeight; ++v) {
    const double yn = (static_cast<double>(v) - m.depth.cy) / m.depth.fy;
    for (std::size_t u = 0; u < kWidth; ++u) {
      const std::uint16_t z = table.to_mm(disparity[v * kWidth + u]);
      if (z == 0) continue;
      const double xn = (static_cast<double>(u) - m.depth.cx) / m.depth.fx;
      const double X = xn * z, Y = yn * z, Z = z;
      const double xr = R[0] * X + R[1] * Y + R[2] * Z + tx;
      const double yr = R[3] * X + R[4] * Y + R[5] * Z + ty;
      const double zr = R[6] * X + R[7] * Y + R[8] * Z + tz;
      if (zr <= 0) continue;
      const long ur = std::lround(m.rgb.fx * xr / zr + m.rgb.cx);
      const long vr = std::lround(m.rgb.fy * yr / zr + m.rgb.cy);
      if (ur < 0 || vr < 0 || ur >= static_cast<long>(kWidth) || vr >= static_cast<long>(kHeight)) continue;
      std::uint16_t& o = out_mm[static_cast<std::size_t>(vr) * kWidth + static_cast<std::size_t>(ur)];
      const auto zmm = static_cast<std::uint16_t>(std::lround(zr));
      if (o == 0 || zmm < o) o = zmm;
    }
  }
  return out_of_range;
}

}  // namespace taskrec::hal

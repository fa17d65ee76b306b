#pragma once
// The Kinect v1's optics and depth coding, shared by every backend: intrinsics of the colour and depth
// cameras, the disparity-to-depth curve and the depth-to-colour registration. The values come from
// config/runtime.yaml (`kinect:`), which documents each; nothing here reads files.
#include <array>
#include <cstdint>

#include "hal/frame.hpp"

namespace taskrec::hal {

struct Intrinsics {
  double fx = 525.0, fy = 525.0;  // pixels
  double cx = 319.5, cy = 239.5;  // pixels
};

struct KinectModel {
  Intrinsics rgb;                      // the colour camera; depth_mm is registered to it
  Intrinsics depth{594.21, 591.04, 339.5, 242.7};  // the IR camera the disparity is measured in
  // depth_m = 1 / (disparity_a * raw + disparity_b), libfreenect's glpclview.c fit.
  double disparity_a = -0.0030711;     // 1/m per disparity unit
  double disparity_b = 3.3309495;      // 1/m
  double min_depth_mm = 400.0;         // readings nearer than this are no reading (the Kinect's range)
  double max_depth_mm = 8000.0;        // and farther than this
  // Depth camera -> colour camera: p_rgb = R p_depth + t (metres).
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> translation{-0.025, 0.0, 0.0};
};

// raw 11-bit disparity <-> millimetres through a table built once (no per-pixel division for raw -> mm).
class DisparityTable {
 public:
  void build(const KinectModel& model);
  // 0 for kInvalidDisparity and for depths outside [min, max].
  std::uint16_t to_mm(std::uint16_t raw) const { return raw < kTable ? mm_[raw] : 0; }
  // The raw value whose depth is nearest `mm`; kInvalidDisparity for 0 or out of range.
  std::uint16_t to_raw(double mm) const;

 private:
  static constexpr std::size_t kTable = 2048;
  std::array<std::uint16_t, kTable> mm_{};
  double a_ = 0, b_ = 0;
  double min_mm_ = 0, max_mm_ = 0;
};

// Depth-camera disparity -> depth in mm in the colour camera's pixels, nearest surface wins. `out` is
// overwritten (0 where nothing projects). Returns how many values were above 11 bits (out of the sensor's
// range: read as no reading, reported by the loop as a fault). No allocation.
std::uint32_t register_depth(const KinectModel& model, const DisparityTable& table, const std::uint16_t* disparity,
                             std::uint16_t* out_mm);
// Disparity already in the colour camera's pixels (the simulator's) -> mm, pixel by pixel; returns the same
// count as register_depth.
std::uint32_t convert_depth(const DisparityTable& table, const std::uint16_t* disparity, std::uint16_t* out_mm);

}  // namespace taskrec::hal

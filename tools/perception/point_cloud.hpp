#pragma once
// Readers of real frames for the tools: PCD files (PCL's format) and 16-bit depth images with intrinsics.
// Host-side: they allocate, and return false with one line naming the file and the field on bad input.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/objects/depth_to_points.hpp"

namespace cv {
class Mat;
}

namespace taskrec::tools {

struct PointCloud {
  std::size_t width = 0;   // points per row; the point count when unorganised
  std::size_t height = 1;  // rows; 1 when unorganised
  std::vector<float> xyz;  // 3 floats per point, NaN for holes, metres in the camera frame
  std::vector<std::uint8_t> rgb;  // 3 bytes per point when has_rgb
  bool has_rgb = false;
  std::size_t size() const { return xyz.size() / 3; }
  bool organised() const { return height > 1; }
};

// PCD v0.5-0.7, DATA ascii, binary or binary_compressed (LZF, fields stored as columns), organised or
// not. Needs float x, y and z fields; reads rgb/rgba (packed B, G, R, A) when present; skips the others.
bool read_pcd(const std::string& path, PointCloud& cloud, std::string& error);

// The largest PCD and depth image file the readers accept: a Kinect frame's cloud in ASCII is about 20 MB.
inline constexpr std::size_t kMaxPcdBytes = std::size_t{128} << 20;
inline constexpr std::size_t kMaxDepthImageBytes = std::size_t{64} << 20;

// PCD from the file's bytes (`name` in messages): the same reader, for tests and the fuzz target.
bool parse_pcd(const std::string& bytes, const std::string& name, PointCloud& cloud, std::string& error);

// A 16-bit depth PNG or TIFF from its bytes: the header's width and height are checked against the Kinect
// frame before OpenCV decodes anything, and OpenCV's own failures become `error`. `depth` is continuous.
bool decode_depth_image(const std::string& bytes, const std::string& name, cv::Mat& depth, std::string& error);
// The same from a regular file of at most kMaxDepthImageBytes.
bool read_depth_mm(const std::string& path, cv::Mat& depth, std::string& error);

// A 16-bit single-channel depth image in millimetres (PNG or TIFF, 0 = no reading) to an organised cloud
// with the intrinsics. The image must be the Kinect frame size (capacity::kFrameWidth x kFrameHeight).
bool read_depth_image(const std::string& path, const objects::Intrinsics& intrinsics, PointCloud& cloud,
                      std::string& error);

// "fx,fy,cx,cy" to intrinsics; false with `error` naming the field.
bool parse_intrinsics(const std::string& text, objects::Intrinsics& out, std::string& error);

}  // namespace taskrec::tools

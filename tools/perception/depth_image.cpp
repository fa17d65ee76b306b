// Depth images (16-bit PNG or TIFF in millimetres) to organised clouds, and the --intrinsics argument.
#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "algo/capacity.hpp"
#include "tools/perception/point_cloud.hpp"

namespace taskrec::tools {

bool parse_intrinsics(const std::string& text, objects::Intrinsics& out, std::string& error) {
  static const char* const names[4] = {"fx", "fy", "cx", "cy"};
  float v[4] = {0, 0, 0, 0};
  std::size_t pos = 0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t end = k < 3 ? text.find(',', pos) : text.size();
    const std::string item = end == std::string::npos ? std::string() : text.substr(pos, end - pos);
    if (end == std::string::npos || (k == 3 && item.empty())) {
      const int missing = k == 3 ? 3 : k + 1;  // no comma after a value: the next one is missing
      error = std::string("intrinsics `").append(text).append("`: ").append(names[missing])
                  .append(" missing (fx,fy,cx,cy)");
      return false;
    }
    char* stop = nullptr;
    v[k] = std::strtof(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || !std::isfinite(v[k]) || (k < 2 && !(v[k] > 0))) {
      error = std::string("intrinsics `").append(text).append("`: ").append(names[k]).append(" is `").append(item)
                  .append("`, not ").append(k < 2 ? "a positive number" : "a number");
      return false;
    }
    pos = end + 1;
  }
  out = objects::Intrinsics{v[0], v[1], v[2], v[3]};
  return true;
}

bool read_depth_image(const std::string& path, const objects::Intrinsics& intrinsics, PointCloud& cloud,
                      std::string& error) {
  const cv::Mat depth = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  if (depth.empty()) {
    error = std::string(path).append(": cannot be read as an image");
    return false;
  }
  if (depth.type() != CV_16UC1) {
    error = std::string(path).append(": depth image is not 16-bit single-channel (millimetres): it has ")
                .append(std::to_string(depth.channels())).append(" channel(s) of ")
                .append(std::to_string(8 * depth.elemSize1())).append(" bits");
    return false;
  }
  if (static_cast<std::size_t>(depth.cols) != capacity::kFrameWidth ||
      static_cast<std::size_t>(depth.rows) != capacity::kFrameHeight) {
    error = std::string(path).append(": depth image is ").append(std::to_string(depth.cols)).append("x")
                .append(std::to_string(depth.rows)).append(", the Kinect frame is ")
                .append(std::to_string(capacity::kFrameWidth)).append("x").append(std::to_string(capacity::kFrameHeight));
    return false;
  }
  const cv::Mat d = depth.isContinuous() ? depth : depth.clone();
  cloud = PointCloud{};
  cloud.width = static_cast<std::size_t>(d.cols);
  cloud.height = static_cast<std::size_t>(d.rows);
  cloud.xyz.assign(3 * cloud.width * cloud.height, 0.0f);
  objects::depth_to_points(d.ptr<std::uint16_t>(), cloud.width, cloud.height, intrinsics, 0.001f, cloud.xyz.data());
  return true;
}

}  // namespace taskrec::tools

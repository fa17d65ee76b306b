// Depth images (16-bit PNG or TIFF in millimetres) to organised clouds, and the --intrinsics argument.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "algo/capacity.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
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
      error = std::string("intrinsics `").append(hal::excerpt(text)).append("`: ").append(names[missing])
                  .append(" missing (fx,fy,cx,cy)");
      return false;
    }
    char* stop = nullptr;
    v[k] = std::strtof(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || !std::isfinite(v[k]) || (k < 2 && !(v[k] > 0))) {
      error = std::string("intrinsics `").append(hal::excerpt(text)).append("`: ").append(names[k]).append(" is `").append(item)
                  .append("`, not ").append(k < 2 ? "a positive number" : "a number");
      return false;
    }
    pos = end + 1;
  }
  out = objects::Intrinsics{v[0], v[1], v[2], v[3]};
  return true;
}

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// Width and height from a TIFF's first image file directory (tags 256 ImageWidth, 257 ImageLength).
bool tiff_size(const std::uint8_t* d, std::size_t n, std::uint64_t& width, std::uint64_t& height, std::string& what) {
  const bool little = d[0] == 'I';
  const auto u16 = [&](std::size_t at) -> std::uint32_t {
    return little ? std::uint32_t{d[at]} | (std::uint32_t{d[at + 1]} << 8) : (std::uint32_t{d[at]} << 8) | d[at + 1];
  };
  const auto u32 = [&](std::size_t at) -> std::uint32_t {
    return little ? u16(at) | (u16(at + 2) << 16) : (u16(at) << 16) | u16(at + 2);
  };
  if (n < 8 || u16(2) != 42) {
    what = "a TIFF header without the version 42 (BigTIFF is not read)";
    return false;
  }
  const std::size_t ifd = u32(4);
  if (ifd > n || n - ifd < 2) {
    what = "TIFF: the first directory's offset is past the end of the file";
    return false;
  }
  const std::size_t entries = u16(ifd);
  if ((n - ifd - 2) / 12 < entries) {
    what = "TIFF: the first directory's entries run past the end of the file";
    return false;
  }
  width = height = 0;
  for (std::size_t e = 0; e < entries; ++e) {
    const std::size_t at = ifd + 2 + 12 * e;
    const std::uint32_t tag = u16(at), type = u16(at + 2);
    if (tag != 256 && tag != 257) continue;
    const std::uint64_t v = type == 3 ? u16(at + 8) : type == 4 ? u32(at + 8) : 0;  // SHORT or LONG
    (tag == 256 ? width : height) = v;
  }
  if (width == 0 || height == 0) {
    what = "TIFF: no ImageWidth and ImageLength in the first directory";
    return false;
  }
  return true;
}

}  // namespace

bool decode_depth_image(const std::string& bytes, const std::string& name, cv::Mat& depth, std::string& error) {
  const auto* d = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::size_t n = bytes.size();
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::uint64_t width = 0, height = 0;
  std::string what;
  if (n >= 8 && std::memcmp(d, kPng, 8) == 0) {
    // The IHDR chunk comes first: length 13, type, width and height big-endian.
    if (n < 24 || be32(d + 8) != 13 || std::memcmp(d + 12, "IHDR", 4) != 0) {
      error = name + ": a PNG without its IHDR chunk first";
      return false;
    }
    width = be32(d + 16);
    height = be32(d + 20);
  } else if (n >= 4 && ((d[0] == 'I' && d[1] == 'I') || (d[0] == 'M' && d[1] == 'M'))) {
    if (!tiff_size(d, n, width, height, what)) {
      error = name + ": " + what;
      return false;
    }
  } else {
    error = name + ": not a PNG or TIFF file (a depth image is a 16-bit PNG or TIFF in millimetres)";
    return false;
  }
  // The size is checked before OpenCV decodes anything: only the Kinect frame is read.
  if (width != capacity::kFrameWidth || height != capacity::kFrameHeight) {
    error = name + ": depth image is " + std::to_string(width) + "x" + std::to_string(height) +
            " (its header), the Kinect frame is " + std::to_string(capacity::kFrameWidth) + "x" +
            std::to_string(capacity::kFrameHeight);
    return false;
  }
  try {
    const cv::Mat buffer(1, static_cast<int>(n), CV_8UC1, const_cast<std::uint8_t*>(d));
    depth = cv::imdecode(buffer, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    error = name + ": cannot be decoded: " + hal::excerpt(e.what(), 200);
    return false;
  }
  if (depth.empty()) {
    error = name + ": cannot be decoded as an image";
    return false;
  }
  if (depth.type() != CV_16UC1) {
    error = name + ": depth image is not 16-bit single-channel (millimetres): it has " +
            std::to_string(depth.channels()) + " channel(s) of " + std::to_string(8 * depth.elemSize1()) + " bits";
    return false;
  }
  if (static_cast<std::size_t>(depth.cols) != capacity::kFrameWidth ||
      static_cast<std::size_t>(depth.rows) != capacity::kFrameHeight) {
    error = name + ": depth image decodes to " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
            ", the Kinect frame is " + std::to_string(capacity::kFrameWidth) + "x" +
            std::to_string(capacity::kFrameHeight);
    return false;
  }
  if (!depth.isContinuous()) depth = depth.clone();
  return true;
}

bool read_depth_mm(const std::string& path, cv::Mat& depth, std::string& error) {
  std::string bytes;
  if (hal::read_whole_file(path, kMaxDepthImageBytes, bytes, error) != hal::HalStatus::kOk) return false;
  return decode_depth_image(bytes, path, depth, error);
}

bool read_depth_image(const std::string& path, const objects::Intrinsics& intrinsics, PointCloud& cloud,
                      std::string& error) {
  cv::Mat d;
  if (!read_depth_mm(path, d, error)) return false;
  cloud = PointCloud{};
  cloud.width = static_cast<std::size_t>(d.cols);
  cloud.height = static_cast<std::size_t>(d.rows);
  cloud.xyz.assign(3 * cloud.width * cloud.height, 0.0f);
  objects::depth_to_points(d.ptr<std::uint16_t>(), cloud.width, cloud.height, intrinsics, 0.001f, cloud.xyz.data());
  return true;
}

}  // namespace taskrec::tools

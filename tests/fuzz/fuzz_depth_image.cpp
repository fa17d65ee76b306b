// 16-bit depth PNG and TIFF through the project's reader: the header's size checked before OpenCV decodes
// (taskrec-perceive, taskrec-depth-skeleton).
#include <opencv2/core.hpp>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/perception/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {
    cv::setNumThreads(1);
    return true;
  }();
  (void)quiet;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  cv::Mat depth;
  std::string error;
  if (!taskrec::tools::decode_depth_image(bytes, "fuzz.png", depth, error)) {
    taskrec::fuzz::require(!error.empty());
    return 0;
  }
  taskrec::fuzz::require(depth.type() == CV_16UC1 && depth.cols == 640 && depth.rows == 480 && depth.isContinuous());
  return 0;
}

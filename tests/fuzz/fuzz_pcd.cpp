// PCD files in the three encodings (ascii, binary, binary_compressed): taskrec-perceive's reader.
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/perception/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  taskrec::tools::PointCloud cloud;
  std::string error;
  if (!taskrec::tools::parse_pcd(bytes, "fuzz.pcd", cloud, error)) {
    taskrec::fuzz::require(!error.empty());
    return 0;
  }
  taskrec::fuzz::require(cloud.xyz.size() == 3 * cloud.width * cloud.height);
  taskrec::fuzz::require(!cloud.has_rgb || cloud.rgb.size() == cloud.xyz.size());
  return 0;
}

// fakenect's PGM depth and PPM colour frames, decoded as the replay's grab() decodes them; the first byte
// picks which.
#include <vector>

#include "hal/replay/fakenect_format.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taskrec::hal;
  if (size < 1) return 0;
  static std::vector<std::uint16_t> disparity(kPixels);
  static std::vector<std::uint8_t> rgb(kPixels * 3);
  char error[256];
  const HalStatus s = data[0] & 1
                          ? fakenect::decode_rgb(data + 1, size - 1, "frame.ppm", rgb.data(), error, sizeof error)
                          : fakenect::decode_depth(data + 1, size - 1, "frame.pgm", disparity.data(), error, sizeof error);
  if (s != HalStatus::kOk) taskrec::fuzz::require(error[0] != '\0');
  return 0;
}

// The LZF decoder of binary_compressed PCD on its own: the first two bytes state the uncompressed size.
#include <vector>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/perception/lzf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t out_size = static_cast<std::size_t>(data[0]) << 8 | data[1];
  std::vector<std::uint8_t> out(out_size);
  std::string error;
  if (!taskrec::tools::lzf_decompress(data + 2, size - 2, out.data(), out_size, error))
    taskrec::fuzz::require(!error.empty());
  return 0;
}

#include "tools/perception/lzf.hpp"

namespace taskrec::tools {

// The stream is a sequence of runs, each led by a control byte c:
//   c < 32:  a literal run of c + 1 bytes follows;
//   c >= 32: a back-reference of length (c >> 5) + 2 (a length field of 7 adds the next byte), at distance
//            ((c & 31) << 8) + next byte + 1 behind the output's end; it may overlap what it writes.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size,
                    std::string& error) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned c = in[ip++];
    if (c < 32) {
      const std::size_t len = c + 1;
      if (ip + len > in_size) {
        error = "LZF literal run past the end of the compressed data";
        return false;
      }
      if (op + len > out_size) {
        error = "LZF data decompresses to more than the stated uncompressed size";
        return false;
      }
      for (std::size_t k = 0; k < len; ++k) out[op++] = in[ip++];
      continue;
    }
    std::size_t len = c >> 5;
    if (len == 7) {
      if (ip >= in_size) {
        error = "LZF back-reference cut off";
        return false;
      }
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) {
      error = "LZF back-reference cut off";
      return false;
    }
    const std::size_t distance = ((static_cast<std::size_t>(c & 31) << 8) | in[ip++]) + 1;
    if (distance > op) {
      error = "LZF back-reference before the start of the data";
      return false;
    }
    if (op + len > out_size) {
      error = "LZF data decompresses to more than the stated uncompressed size";
      return false;
    }
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - distance];
  }
  if (op != out_size) {
    error = std::string("LZF data decompresses to ").append(std::to_string(op)).append(" bytes, not the stated ")
                .append(std::to_string(out_size));
    return false;
  }
  return true;
}

}  // namespace taskrec::tools

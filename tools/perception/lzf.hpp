#pragma once
// LZF decompression (Marc Lehmann's liblzf format, as PCL's binary_compressed PCD uses it).
#include <cstddef>
#include <cstdint>
#include <string>

namespace taskrec::tools {

// Decompresses `in` into exactly `out_size` bytes of `out`. False with `error` set when the stream is
// malformed: a back-reference before the start, a run past either end, or a size other than `out_size`.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out, std::size_t out_size,
                    std::string& error);

}  // namespace taskrec::tools

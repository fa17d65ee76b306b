#pragma once
// A bounded, printable quote of bad input for a one-line message: a 1 MB label or a line of binary bytes
// must not come back whole. Shared by the start-up readers and the tools.
#include <cstddef>
#include <string>
#include <string_view>

namespace taskrec::hal {

// At most `max_bytes` of `bytes` (cut at a character boundary, then `...` and the full length in bytes),
// with printable ASCII as it is and every other byte escaped: NUL as `\0`, tab, CR and LF as `\t`, `\r`,
// `\n`, the rest as `\xNN`. The result is plain ASCII, so it is valid UTF-8 and safe inside JSON.
std::string excerpt(std::string_view bytes, std::size_t max_bytes = 64);

}  // namespace taskrec::hal

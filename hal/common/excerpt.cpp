#include "hal/common/excerpt.hpp"

#include <cstdio>

namespace taskrec::hal {

std::string excerpt(std::string_view bytes, std::size_t max_bytes) {
  std::string out;
  std::size_t k = 0;
  for (; k < bytes.size() && out.size() < max_bytes; ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
    } else if (c == 0) {
      out.append("\\0");
    } else if (c == '\t') {
      out.append("\\t");
    } else if (c == '\r') {
      out.append("\\r");
    } else if (c == '\n') {
      out.append("\\n");
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(c));
      out.append(hex);
    }
  }
  if (k < bytes.size()) out.append("...(").append(std::to_string(bytes.size())).append(" bytes)");
  return out;
}

}  // namespace taskrec::hal

#include "firmware_like/io/yaml_fields.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "hal/common/excerpt.hpp"

namespace taskrec::io {

bool scalar_to_number(const std::string& s, bool integer, double& out, std::string& why) {
  const std::size_t nul = s.find('\0');
  if (nul != std::string::npos) {
    why = "found `" + hal::excerpt(s) + "`: a NUL byte at offset " + std::to_string(nul) + " inside the number";
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = integer ? static_cast<double>(std::strtoll(s.c_str(), &end, 10)) : std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    why = "found `" + hal::excerpt(s) + "`";
    return false;
  }
  if (!integer && std::isnan(v)) {
    why = "found `" + hal::excerpt(s) + "`, which is NaN";
    return false;
  }
  if (!integer && std::isinf(v) && errno != ERANGE) {
    why = "found `" + hal::excerpt(s) + "`, which is infinite";
    return false;
  }
  if (errno == ERANGE || !std::isfinite(v)) {
    // strtod sets ERANGE on underflow as well: a denormal or a zero from many digits is still a number.
    if (!integer && std::isfinite(v) && std::fabs(v) < 1.0) {
      out = v;
      return true;
    }
    why = "found `" + hal::excerpt(s) + "`, beyond the range of " + (integer ? "a 64-bit integer" : "a double");
    return false;
  }
  out = v;
  return true;
}

bool YamlFields::fail(int line, const std::string& what) {
  error_ = std::string(file_).append(":").append(std::to_string(line)).append(": ").append(what);
  return false;
}

bool YamlFields::mapping(const YamlNode& node, const std::string& what, std::initializer_list<const char*> allowed) {
  if (!node.is_map()) return fail(node.line, std::string("`").append(what).append("` must be a mapping"));
  for (std::size_t k = 0; k < node.map.size(); ++k) {
    bool known = false;
    for (const char* a : allowed) known = known || node.map[k].first == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list.append(list.empty() ? "" : ", ").append(a);
      const int line = k < node.key_lines.size() ? node.key_lines[k] : node.line;
      return fail(line, std::string("unknown key `").append(hal::excerpt(node.map[k].first)).append("` in `").append(what).append(
                            "` (known: ").append(list).append(")"));
    }
  }
  return true;
}

bool YamlFields::number(const YamlNode& node, const std::string& field, double lo, double hi, double& out) {
  if (!node.is_scalar() || node.scalar.empty()) return fail(node.line, "`" + field + "` must be a number");
  double v = 0;
  std::string why;
  if (!scalar_to_number(node.scalar, false, v, why)) return fail(node.line, "`" + field + "` must be a number, " + why);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;  // %g-like: 1e-300, 0.5, 1e+06
    os << "`" << field << "` = " << hal::excerpt(node.scalar) << " is outside [" << lo << ", " << hi << "]";
    return fail(node.line, os.str());
  }
  out = v;
  return true;
}

bool YamlFields::integer(const YamlNode& node, const std::string& field, long long lo, long long hi,
                         long long& out) {
  if (!node.is_scalar() || node.scalar.empty()) return fail(node.line, "`" + field + "` must be an integer");
  double d = 0;
  std::string why;
  if (!scalar_to_number(node.scalar, true, d, why)) return fail(node.line, "`" + field + "` must be an integer, " + why);
  const long long v = std::strtoll(node.scalar.c_str(), nullptr, 10);
  if (v < lo || v > hi) {
    return fail(node.line, "`" + field + "` = " + hal::excerpt(node.scalar) + " is outside [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "]");
  }
  out = v;
  return true;
}

bool YamlFields::text(const YamlNode& node, const std::string& field, std::string& out) {
  if (!node.is_scalar()) return fail(node.line, "`" + field + "` must be a single value");
  out = node.scalar;
  return true;
}

bool YamlFields::number(const YamlNode* map, const char* key, double lo, double hi, double& out) {
  const YamlNode* n = map ? map->find(key) : nullptr;
  return !n || number(*n, key, lo, hi, out);
}

bool YamlFields::number(const YamlNode* map, const char* key, double lo, double hi, float& out) {
  double v = out;
  if (!number(map, key, lo, hi, v)) return false;
  out = static_cast<float>(v);
  return true;
}

bool YamlFields::integer(const YamlNode* map, const char* key, long long lo, long long hi, long long& out) {
  const YamlNode* n = map ? map->find(key) : nullptr;
  return !n || integer(*n, key, lo, hi, out);
}

bool YamlFields::text(const YamlNode* map, const char* key, std::string& out) {
  const YamlNode* n = map ? map->find(key) : nullptr;
  return !n || text(*n, key, out);
}

bool YamlFields::numbers(const YamlNode* map, const char* key, std::size_t n, double* out) {
  const YamlNode* node = map ? map->find(key) : nullptr;
  if (!node) return true;
  if (!node->is_sequence() || node->items.size() != n) {
    return fail(node->line, std::string("`").append(key).append("` must be a list of ").append(std::to_string(n)).append(
                                " numbers"));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!number(node->items[k], key, -1e9, 1e9, out[k])) return false;
  }
  return true;
}

}  // namespace taskrec::io

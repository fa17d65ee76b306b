#include "tools/common/cli_args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "hal/common/excerpt.hpp"

namespace taskrec::tools {

bool parse_count(std::string_view text, unsigned long long lo, unsigned long long hi, unsigned long long& out) {
  if (text.empty() || text.size() > 20) return false;
  unsigned long long v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    const unsigned long long d = static_cast<unsigned long long>(c - '0');
    if (v > (~0ull - d) / 10) return false;
    v = v * 10 + d;
  }
  if (v < lo || v > hi) return false;
  out = v;
  return true;
}

bool parse_real(std::string_view text, double lo, double hi, double& out) {
  if (text.empty() || text.size() > 64) return false;
  const std::string s(text);
  if (s.find_first_of(" \t\n\r\f\v") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v) || errno == ERANGE) return false;
  if (!(v >= lo && v <= hi)) return false;
  out = v;
  return true;
}

namespace {

UsageError option_error(std::string_view option, std::string_view text, std::string_view what) {
  return UsageError(std::string(option).append(" ").append(hal::excerpt(text)).append(": expected ").append(what));
}

}  // namespace

unsigned long long count_option(std::string_view option, std::string_view text, unsigned long long lo,
                                unsigned long long hi, std::string_view what) {
  unsigned long long v = 0;
  if (!parse_count(text, lo, hi, v)) throw option_error(option, text, what);
  return v;
}

double real_option(std::string_view option, std::string_view text, double lo, double hi, std::string_view what) {
  double v = 0;
  if (!parse_real(text, lo, hi, v)) throw option_error(option, text, what);
  return v;
}

}  // namespace taskrec::tools

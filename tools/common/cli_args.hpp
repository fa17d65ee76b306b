#pragma once
// The tools' command-line numbers and output paths, checked the same way in every tool: a number is the
// whole argument, finite and inside its range, or the tool stops with one line
//   TOOL: OPTION VALUE: expected WHAT
// and exit status 2 (bad input). An output that cannot be written is exit status 1.
#include <stdexcept>
#include <string>
#include <string_view>

namespace taskrec::tools {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitOutputFailed = 1;

// A bad command-line value: what() is the whole message line, without the tool's name.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A decimal whole number in [lo, hi], all of `text` (no sign, no blanks); false otherwise.
bool parse_count(std::string_view text, unsigned long long lo, unsigned long long hi, unsigned long long& out);
// A finite decimal number in [lo, hi], all of `text`; false for NaN, infinities and trailing characters.
bool parse_real(std::string_view text, double lo, double hi, double& out);

// The same, throwing UsageError("OPTION VALUE: expected WHAT") with a bounded excerpt of the value.
unsigned long long count_option(std::string_view option, std::string_view text, unsigned long long lo,
                                unsigned long long hi, std::string_view what);
double real_option(std::string_view option, std::string_view text, double lo, double hi, std::string_view what);

// An image file OpenCV can write at `path`: its extension names a format OpenCV writes, and the path is not
// an existing directory. False with `error` naming the path.
bool check_image_output(const std::string& path, std::string& error);

}  // namespace taskrec::tools

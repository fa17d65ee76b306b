#pragma once
// A JSON writer into a caller's fixed buffer: no allocation, no exceptions, so the loop can emit events.
// Numbers are written with %.9g, so the same values always give the same bytes (events of a replayed
// recording are compared byte for byte). Overflow is a flag, and the line is then cut, never overrun.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string_view>

namespace taskrec::events {

class JsonWriter {
 public:
  JsonWriter(char* buffer, std::size_t capacity) : buf_(buffer), cap_(capacity) { clear(); }

  void clear() {
    len_ = 0;
    depth_ = 0;
    overflow_ = false;
    first_[0] = true;
    if (cap_) buf_[0] = '\0';
  }

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }

  // `"name":` inside an object; the value call that follows writes no comma.
  void key(std::string_view name) {
    separate();
    quoted(name);
    put(':');
    after_key_ = true;
  }
  void string(std::string_view v) {
    separate();
    quoted(v);
  }
  void number(double v) {
    separate();
    if (!std::isfinite(v)) {
      append("null");
      return;
    }
    char tmp[32];
    const int n = std::snprintf(tmp, sizeof tmp, "%.9g", v == 0.0 ? 0.0 : v);
    append(std::string_view(tmp, n > 0 ? static_cast<std::size_t>(n) : 0));
  }
  void integer(long long v) {
    separate();
    char tmp[24];
    const int n = std::snprintf(tmp, sizeof tmp, "%lld", v);
    append(std::string_view(tmp, n > 0 ? static_cast<std::size_t>(n) : 0));
  }
  void boolean(bool v) {
    separate();
    append(v ? "true" : "false");
  }
  void null() {
    separate();
    append("null");
  }

  std::string_view view() const { return {buf_, len_}; }
  bool overflowed() const { return overflow_; }

 private:
  static constexpr int kMaxDepth = 16;

  void open(char c) {
    separate();
    put(c);
    if (depth_ + 1 < kMaxDepth) first_[++depth_] = true;
  }
  void close(char c) {
    if (depth_ > 0) --depth_;
    put(c);
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_[depth_]) put(',');
    first_[depth_] = false;
  }
  // A JSON string: `"` and `\` escaped, control bytes as \u00XX, valid UTF-8 copied as it is and every
  // byte that does not start a valid UTF-8 sequence (a stray continuation byte, an overlong form, a
  // surrogate, a code point above U+10FFFF, a sequence cut short) written as \ufffd, so a line is valid
  // UTF-8 JSON whatever bytes a file name or a label held.
  void quoted(std::string_view s) {
    put('"');
    std::size_t k = 0;
    while (k < s.size()) {
      const auto c = static_cast<unsigned char>(s[k]);
      if (c == '"' || c == '\\') {
        put('\\');
        put(static_cast<char>(c));
        ++k;
      } else if (c < 0x20) {
        char tmp[8];
        std::snprintf(tmp, sizeof tmp, "\\u%04x", static_cast<unsigned>(c));
        append(tmp);
        ++k;
      } else if (c < 0x80) {
        put(static_cast<char>(c));
        ++k;
      } else {
        const std::size_t n = utf8_length(s, k);
        if (n == 0) {
          append("\\ufffd");
          ++k;
        } else {
          append(s.substr(k, n));
          k += n;
        }
      }
    }
    put('"');
  }
  // The length of the valid UTF-8 sequence of 2 to 4 bytes at s[k], or 0 when it is not one (RFC 3629).
  static std::size_t utf8_length(std::string_view s, std::size_t k) {
    const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[k + i]); };
    const unsigned c = b(0);
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xbf;  // the range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      n = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      n = 3;
      if (c == 0xe0) lo = 0xa0;  // no overlong form
      if (c == 0xed) hi = 0x9f;  // no UTF-16 surrogate
    } else if (c >= 0xf0 && c <= 0xf4) {
      n = 4;
      if (c == 0xf0) lo = 0x90;  // no overlong form
      if (c == 0xf4) hi = 0x8f;  // nothing above U+10FFFF
    } else {
      return 0;
    }
    if (k + n > s.size() || b(1) < lo || b(1) > hi) return 0;
    for (std::size_t i = 2; i < n; ++i) {
      if (b(i) < 0x80 || b(i) > 0xbf) return 0;
    }
    return n;
  }
  void append(std::string_view s) {
    for (char c : s) put(c);
  }
  void put(char c) {
    if (len_ + 1 >= cap_) {
      overflow_ = true;
      return;
    }
    buf_[len_++] = c;
    buf_[len_] = '\0';
  }

  char* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;
  int depth_ = 0;
  bool first_[kMaxDepth] = {};
  bool after_key_ = false;
  bool overflow_ = false;
};

}  // namespace taskrec::events

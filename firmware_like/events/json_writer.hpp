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
  void quoted(std::string_view s) {
    put('"');
    for (char c : s) {
      if (c == '"' || c == '\\') {
        put('\\');
        put(c);
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char tmp[8];
        std::snprintf(tmp, sizeof tmp, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        append(tmp);
      } else {
        put(c);
      }
    }
    put('"');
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

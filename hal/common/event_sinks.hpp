#pragma once
// Event sinks: a POSIX file descriptor (a file or stdout) and a fixed block of memory for tests. Both
// write without allocating.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "hal/event_sink.hpp"

namespace taskrec::hal {

class FdEventSink final : public EventSink {
 public:
  FdEventSink() = default;
  ~FdEventSink() override;
  FdEventSink(const FdEventSink&) = delete;
  FdEventSink& operator=(const FdEventSink&) = delete;
  // "-" is stdout. Creates or truncates the file; false with `error` naming it on failure.
  bool open(const std::string& path, std::string& error);
  bool write_line(std::string_view line) override;
  bool flush() override;

 private:
  int fd_ = -1;
  bool owned_ = false;
};

// Keeps every line in one buffer reserved at construction; a line that does not fit is refused (counted).
class MemoryEventSink final : public EventSink {
 public:
  explicit MemoryEventSink(std::size_t capacity_bytes) { text_.reserve(capacity_bytes); }
  bool write_line(std::string_view line) override;
  bool flush() override { return true; }
  const std::string& text() const { return text_; }
  std::size_t lines() const { return lines_; }
  std::size_t refused() const { return refused_; }
  void clear() { text_.clear(); lines_ = 0; refused_ = 0; }

 private:
  std::string text_;
  std::size_t lines_ = 0, refused_ = 0;
};

}  // namespace taskrec::hal

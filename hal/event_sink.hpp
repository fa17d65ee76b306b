#pragma once
// Where the loop's JSON event lines go: a file, stdout, or a test's memory.
#include <cstdint>
#include <string_view>

namespace taskrec::hal {

class EventSink {
 public:
  virtual ~EventSink() = default;
  // Writes one line (without its newline; the sink adds it). false: the line was not written.
  virtual bool write_line(std::string_view line) = 0;
  virtual bool flush() = 0;
  // Lines taken by write_line() but dropped by design on the way (a datagram sink whose receiver could not
  // take them); a file or memory sink drops none.
  virtual std::uint64_t dropped() const { return 0; }
};

}  // namespace taskrec::hal

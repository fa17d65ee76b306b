#pragma once
// The receiving end of the runtime's datagram events (`--events udp://...` or `unix:...`): binds the
// address, takes one event line per datagram and follows the events' `seq`, so that every lost line shows
// as a gap.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace taskrec::tools {

// A gap in `seq`: `expected` was due, `got` came; `got - expected` lines were lost.
struct SeqGap {
  std::uint64_t expected = 0, got = 0;
};

class EventListener {
 public:
  EventListener() = default;
  ~EventListener();
  EventListener(const EventListener&) = delete;
  EventListener& operator=(const EventListener&) = delete;

  // Binds `uri` (udp://HOST:PORT, or unix:PATH, whose stale socket file is replaced). A non-loopback
  // address is refused unless `allow_remote`. Throws std::runtime_error naming the address on failure.
  void open(std::string_view uri, bool allow_remote);
  // The next datagram's text, or nothing when none came within `timeout_ms` (-1: wait for ever).
  std::optional<std::string> receive(int timeout_ms);
  // Follows `seq` through `line`: the gap it reveals, if any. A line without `"seq":N` is not counted.
  std::optional<SeqGap> follow(std::string_view line);

  std::uint64_t received() const { return received_; }
  std::uint64_t lost() const { return lost_; }

 private:
  int fd_ = -1;
  std::string unix_path_;  // removed again at close
  std::uint64_t received_ = 0, lost_ = 0, next_seq_ = 0;
  bool any_seq_ = false;
};

// `"seq":N` of an event line, or nothing.
std::optional<std::uint64_t> event_seq(std::string_view line);

}  // namespace taskrec::tools

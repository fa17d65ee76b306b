#pragma once
// Event lines as datagrams to another process on this machine: one line (with its newline) per datagram, to
// a UDP port (`udp://127.0.0.1:PORT`) or a Unix datagram socket (`unix:PATH`).
//
// write_line() never blocks and never allocates: the socket is non-blocking, and a line the kernel cannot
// take at once (the receiver's queue is full, or no receiver is bound) is dropped and counted, never
// retried. The events' gapless `seq` lets a receiver see every loss, including the UDP datagrams the kernel
// accepted and the network then lost, which the sender cannot know about.
//
// A line longer than one datagram can carry is refused at open(): the caller passes the longest line it can
// write (its event buffer's capacity), so a run never sends a truncated line.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/event_sink.hpp"

namespace taskrec::hal {

// Where datagrams go, parsed from `udp://HOST:PORT` (HOST a dotted IPv4 address or `localhost`) or
// `unix:PATH`. false with `error` saying what is wrong with `uri`.
struct DatagramAddress {
  enum class Kind { kUdp, kUnix } kind = Kind::kUdp;
  std::uint32_t ipv4_host_order = 0;  // kUdp
  std::uint16_t port = 0;             // kUdp
  std::string path;                   // kUnix
  bool loopback() const;              // kUnix is always local
};
bool parse_datagram_address(std::string_view uri, DatagramAddress& out, std::string& error);
// True when `uri` names a datagram destination (starts with `udp://` or `unix:`), not a file.
bool is_datagram_uri(std::string_view uri);

// The largest datagram each transport carries here: UDP over IPv4 (65,535 less the IP and UDP headers);
// a Unix datagram is bounded by the socket's send buffer, which open() sets and reads back.
inline constexpr std::size_t kMaxUdpPayload = 65507;

class DatagramEventSink final : public EventSink {
 public:
  DatagramEventSink() = default;
  ~DatagramEventSink() override;
  DatagramEventSink(const DatagramEventSink&) = delete;
  DatagramEventSink& operator=(const DatagramEventSink&) = delete;

  // Opens a non-blocking socket towards `uri`. A destination off this machine is refused unless
  // `allow_remote`; the UDP socket itself is bound to the loopback address unless `allow_remote`, so the
  // process opens no port another machine can reach. `max_line_bytes` is the longest line write_line()
  // will be given; open() fails when that line and its newline do not fit in one datagram.
  bool open(std::string_view uri, bool allow_remote, std::size_t max_line_bytes, std::string& error);

  // Sends the line and its newline as one datagram. true when the kernel took it or it was dropped
  // because the receiver could not take it (counted in dropped()); false on any other socket error or a
  // line longer than the bound given to open().
  bool write_line(std::string_view line) override;
  bool flush() override { return fd_ >= 0; }

  std::uint64_t sent() const { return sent_; }
  std::uint64_t dropped() const override { return dropped_; }

 private:
  int fd_ = -1;
  DatagramAddress address_;
  std::size_t max_line_bytes_ = 0;
  std::uint64_t sent_ = 0, dropped_ = 0;
  // The destination as a socket address (sockaddr_in or sockaddr_un), kept for sendto().
  alignas(8) unsigned char peer_[112] = {};
  unsigned peer_length_ = 0;
};

}  // namespace taskrec::hal

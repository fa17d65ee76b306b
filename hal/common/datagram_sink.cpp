#include "hal/common/datagram_sink.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace taskrec::hal {
namespace {

constexpr std::string_view kUdpScheme = "udp://";
constexpr std::string_view kUnixScheme = "unix:";

// A decimal number in [lo, hi] spelled by the whole of `s`.
bool parse_decimal(std::string_view s, unsigned long lo, unsigned long hi, unsigned long& out) {
  if (s.empty() || s.size() > 10) return false;
  unsigned long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<unsigned long>(c - '0');
  }
  if (v < lo || v > hi) return false;
  out = v;
  return true;
}

bool parse_ipv4(std::string_view s, std::uint32_t& host_order) {
  if (s == "localhost") {
    host_order = INADDR_LOOPBACK;
    return true;
  }
  std::uint32_t v = 0;
  for (int part = 0; part < 4; ++part) {
    const std::size_t dot = part < 3 ? s.find('.') : s.size();
    if (dot == std::string_view::npos) return false;
    unsigned long octet = 0;
    if (!parse_decimal(s.substr(0, dot), 0, 255, octet)) return false;
    v = (v << 8) | static_cast<std::uint32_t>(octet);
    s = part < 3 ? s.substr(dot + 1) : std::string_view();
  }
  host_order = v;
  return true;
}

// The URI as given, cut to a bounded excerpt for a message.
std::string excerpt(std::string_view uri) {
  constexpr std::size_t kMax = 120;
  std::string s(uri.substr(0, kMax));
  if (uri.size() > kMax) s += "...";
  return s;
}

}  // namespace

bool DatagramAddress::loopback() const {
  return kind == Kind::kUnix || (ipv4_host_order >> 24) == 127;
}

bool is_datagram_uri(std::string_view uri) {
  return uri.substr(0, kUdpScheme.size()) == kUdpScheme || uri.substr(0, kUnixScheme.size()) == kUnixScheme;
}

bool parse_datagram_address(std::string_view uri, DatagramAddress& out, std::string& error) {
  if (uri.substr(0, kUnixScheme.size()) == kUnixScheme) {
    const std::string_view path = uri.substr(kUnixScheme.size());
    if (path.empty()) {
      error = "events address `" + excerpt(uri) + "`: `unix:` needs a socket path";
      return false;
    }
    if (path.size() >= sizeof(sockaddr_un{}.sun_path)) {
      error = "events address `" + excerpt(uri) + "`: a Unix socket path has at most " +
              std::to_string(sizeof(sockaddr_un{}.sun_path) - 1) + " bytes";
      return false;
    }
    if (path.find('\0') != std::string_view::npos) {
      error = "events address `" + excerpt(uri) + "`: the socket path holds a NUL byte";
      return false;
    }
    out = DatagramAddress{};
    out.kind = DatagramAddress::Kind::kUnix;
    out.path.assign(path);
    return true;
  }
  if (uri.substr(0, kUdpScheme.size()) != kUdpScheme) {
    error = "events address `" + excerpt(uri) + "`: expected udp://HOST:PORT or unix:PATH";
    return false;
  }
  const std::string_view rest = uri.substr(kUdpScheme.size());
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string_view::npos) {
    error = "events address `" + excerpt(uri) + "`: expected udp://HOST:PORT";
    return false;
  }
  std::uint32_t host = 0;
  if (!parse_ipv4(rest.substr(0, colon), host)) {
    error = "events address `" + excerpt(uri) + "`: the host must be a dotted IPv4 address or localhost";
    return false;
  }
  unsigned long port = 0;
  if (!parse_decimal(rest.substr(colon + 1), 1, 65535, port)) {
    error = "events address `" + excerpt(uri) + "`: the port must be a number in [1, 65535]";
    return false;
  }
  out = DatagramAddress{};
  out.kind = DatagramAddress::Kind::kUdp;
  out.ipv4_host_order = host;
  out.port = static_cast<std::uint16_t>(port);
  return true;
}

DatagramEventSink::~DatagramEventSink() {
  if (fd_ >= 0) ::close(fd_);
}

bool DatagramEventSink::open(std::string_view uri, bool allow_remote, std::size_t max_line_bytes,
                             std::string& error) {
  if (!parse_datagram_address(uri, address_, error)) return false;
  if (!address_.loopback() && !allow_remote) {
    error = "events address `" + excerpt(uri) +
            "` is not on this machine: events go to loopback only unless --events-remote is given";
    return false;
  }
  const std::size_t datagram = max_line_bytes + 1;  // the line and its newline
  const bool udp = address_.kind == DatagramAddress::Kind::kUdp;
  if (udp && datagram > kMaxUdpPayload) {
    error = "events address `" + excerpt(uri) + "`: an event line may take " + std::to_string(datagram) +
            " bytes, more than one UDP datagram carries (" + std::to_string(kMaxUdpPayload) + ")";
    return false;
  }
  fd_ = ::socket(udp ? AF_INET : AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = std::string("cannot open a datagram socket for the events: ") + std::strerror(errno);
    return false;
  }
  // Room for a few of the longest lines, so that a burst of events in one cycle is not dropped by the
  // sender; for a Unix socket this buffer is also the largest datagram it sends.
  int buffer = static_cast<int>(4 * datagram + 4096);
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &buffer, sizeof buffer);
  int granted = 0;
  socklen_t granted_length = sizeof granted;
  if (::getsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &granted, &granted_length) != 0 ||
      static_cast<std::size_t>(granted) < datagram) {
    error = "events address `" + excerpt(uri) + "`: the socket's send buffer (" + std::to_string(granted) +
            " bytes) cannot carry an event line of " + std::to_string(datagram) + " bytes";
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  if (udp) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = 0;
    local.sin_addr.s_addr = htonl(allow_remote ? INADDR_ANY : INADDR_LOOPBACK);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
      error = std::string("cannot bind the events socket: ") + std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      return false;
    }
    sockaddr_in peer{};
    peer.sin_family = AF_INET;
    peer.sin_port = htons(address_.port);
    peer.sin_addr.s_addr = htonl(address_.ipv4_host_order);
    static_assert(sizeof peer <= sizeof peer_);
    std::memcpy(peer_, &peer, sizeof peer);
    peer_length_ = sizeof peer;
  } else {
    sockaddr_un peer{};
    peer.sun_family = AF_UNIX;
    std::memcpy(peer.sun_path, address_.path.data(), address_.path.size());
    static_assert(sizeof peer <= sizeof peer_);
    std::memcpy(peer_, &peer, sizeof peer);
    peer_length_ = static_cast<unsigned>(offsetof(sockaddr_un, sun_path) + address_.path.size() + 1);
  }
  max_line_bytes_ = max_line_bytes;
  sent_ = dropped_ = 0;
  return true;
}

bool DatagramEventSink::write_line(std::string_view line) {
  if (fd_ < 0 || line.size() > max_line_bytes_) return false;
  char newline = '\n';
  iovec parts[2] = {{const_cast<char*>(line.data()), line.size()}, {&newline, 1}};
  msghdr message{};
  message.msg_name = peer_;
  message.msg_namelen = peer_length_;
  message.msg_iov = parts;
  message.msg_iovlen = 2;
  for (;;) {
    if (::sendmsg(fd_, &message, MSG_DONTWAIT | MSG_NOSIGNAL) >= 0) {
      ++sent_;
      return true;
    }
    switch (errno) {
      case EINTR:
        continue;
      // The receiver cannot take it now: its queue is full, it is not bound (yet, or any more), or an
      // earlier datagram was refused by it. Dropped by design; the receiver sees the gap in `seq`.
      case EAGAIN:
#if EWOULDBLOCK != EAGAIN
      case EWOULDBLOCK:
#endif
      case ENOBUFS:
      case ECONNREFUSED:
      case ENOENT:
        ++dropped_;
        return true;
      default:
        return false;
    }
  }
}

}  // namespace taskrec::hal

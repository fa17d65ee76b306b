#include "tools/listen/listener.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hal/common/datagram_sink.hpp"

namespace taskrec::tools {
namespace {

[[noreturn]] void fail(std::string_view uri, const std::string& what) {
  throw std::runtime_error("taskrec-listen: " + std::string(uri.substr(0, 120)) + ": " + what);
}

}  // namespace

EventListener::~EventListener() {
  if (fd_ >= 0) ::close(fd_);
  if (!unix_path_.empty()) ::unlink(unix_path_.c_str());
}

void EventListener::open(std::string_view uri, bool allow_remote) {
  hal::DatagramAddress address;
  std::string error;
  if (!hal::parse_datagram_address(uri, address, error)) throw std::runtime_error("taskrec-listen: " + error);
  if (!address.loopback() && !allow_remote) fail(uri, "not a loopback address (give --remote to listen on it)");
  const bool udp = address.kind == hal::DatagramAddress::Kind::kUdp;
  fd_ = ::socket(udp ? AF_INET : AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail(uri, std::string("socket: ") + std::strerror(errno));
  // A deep queue: the runtime never waits for us, so what does not fit here is lost.
  int buffer = 4 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  if (udp) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(address.port);
    local.sin_addr.s_addr = htonl(address.ipv4_host_order);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
      fail(uri, std::string("bind: ") + std::strerror(errno));
  } else {
    struct stat st {};
    if (::lstat(address.path.c_str(), &st) == 0) {
      if (!S_ISSOCK(st.st_mode)) fail(uri, "exists and is not a socket");
      ::unlink(address.path.c_str());
    }
    sockaddr_un local{};
    local.sun_family = AF_UNIX;
    std::memcpy(local.sun_path, address.path.data(), address.path.size());
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
      fail(uri, std::string("bind: ") + std::strerror(errno));
    unix_path_ = address.path;
  }
}

std::optional<std::string> EventListener::receive(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  for (;;) {
    const int n = ::poll(&p, 1, timeout_ms);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    break;
  }
  std::string text(hal::kMaxUdpPayload + 1, '\0');
  const ssize_t got = ::recv(fd_, text.data(), text.size(), 0);
  if (got < 0) return std::nullopt;
  text.resize(static_cast<std::size_t>(got));
  ++received_;
  return text;
}

std::optional<SeqGap> EventListener::follow(std::string_view line) {
  const auto seq = event_seq(line);
  if (!seq) return std::nullopt;
  std::optional<SeqGap> gap;
  if (any_seq_ && *seq != next_seq_) {
    gap = SeqGap{next_seq_, *seq};
    if (*seq > next_seq_) lost_ += *seq - next_seq_;
  } else if (!any_seq_ && *seq != 0) {
    gap = SeqGap{0, *seq};
    lost_ += *seq;
  }
  any_seq_ = true;
  next_seq_ = *seq + 1;
  return gap;
}

std::optional<std::uint64_t> event_seq(std::string_view line) {
  constexpr std::string_view kKey = "\"seq\":";
  const std::size_t at = line.find(kKey);
  if (at == std::string_view::npos) return std::nullopt;
  std::size_t k = at + kKey.size();
  if (k >= line.size() || line[k] < '0' || line[k] > '9') return std::nullopt;
  std::uint64_t v = 0;
  for (; k < line.size() && line[k] >= '0' && line[k] <= '9'; ++k) {
    if (v > (~0ull - 9) / 10) return std::nullopt;
    v = v * 10 + static_cast<std::uint64_t>(line[k] - '0');
  }
  return v;
}

}  // namespace taskrec::tools

// SystemdNotifier against a local NOTIFY_SOCKET: the messages sd_notify sends, the watchdog interval read
// from WATCHDOG_USEC, and nothing at all outside systemd.
#include <doctest/doctest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/common/systemd_notifier.hpp"
#include "tests/temp_path.hpp"

using namespace taskrec;

namespace {

// A Unix datagram socket standing in for systemd's notification socket.
struct NotifySocket {
  int fd = -1;
  std::string path;
  explicit NotifySocket(const std::string& name) : path(testing::temp_path(name).string()) {
    ::unlink(path.c_str());
    fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  }
  ~NotifySocket() {
    ::close(fd);
    ::unlink(path.c_str());
  }
  // The next message, or "" when none came within `ms`.
  std::string next(int ms) const {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, ms) <= 0) return "";
    char buf[512];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  }
};

}  // namespace

TEST_CASE("systemd notifier: READY, WATCHDOG and STOPPING reach NOTIFY_SOCKET, the interval from WATCHDOG_USEC") {
  NotifySocket socket("notify.sock");
  ::setenv("NOTIFY_SOCKET", socket.path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  hal::SystemdNotifier n;
  CHECK(n.watchdog_interval_us() == 2000000);
  n.ready();
  CHECK(socket.next(1000) == "READY=1");
  n.watchdog();
  n.watchdog();
  CHECK(socket.next(1000) == "WATCHDOG=1");
  CHECK(socket.next(1000) == "WATCHDOG=1");
  n.stopping();
  CHECK(socket.next(1000) == "STOPPING=1");
  CHECK(n.failures() == 0);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

TEST_CASE("systemd notifier: outside systemd every call does nothing and no watchdog is expected") {
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  hal::SystemdNotifier n;
  CHECK(n.watchdog_interval_us() == 0);
  n.ready();
  n.watchdog();
  n.stopping();
  CHECK(n.failures() == 0);
}

TEST_CASE("systemd notifier: a watchdog meant for another process is not ours") {
  ::setenv("WATCHDOG_USEC", "1000000", 1);
  ::setenv("WATCHDOG_PID", "1", 1);
  hal::SystemdNotifier n;
  CHECK(n.watchdog_interval_us() == 0);
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

// SystemdNotifier against a local NOTIFY_SOCKET: the messages sd_notify sends, the watchdog interval read
// from WATCHDOG_USEC, and nothing at all outside systemd.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdlib>
#include <string>

#include "hal/common/systemd_notifier.hpp"
#include "tests/hal/socket_support.hpp"

using namespace taskrec;

TEST_CASE("systemd notifier: READY, WATCHDOG and STOPPING reach NOTIFY_SOCKET, the interval from WATCHDOG_USEC") {
  testing::NotifySocket socket("notify.sock");
  ::setenv("NOTIFY_SOCKET", socket.path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  hal::SystemdNotifier n;
  CHECK(n.watchdog_interval_us() == 2000000);
  n.ready(0);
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
  n.ready(0);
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

TEST_CASE("systemd notifier: the config's watchdog interval goes with READY and replaces the unit's") {
  testing::NotifySocket socket("notify_interval.sock");
  ::setenv("NOTIFY_SOCKET", socket.path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "5000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  hal::SystemdNotifier n;
  CHECK(n.watchdog_interval_us() == 5000000);
  n.ready(2500000);
  CHECK(socket.next(1000) == "READY=1\nWATCHDOG_USEC=2500000");
  CHECK(n.watchdog_interval_us() == 2500000);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

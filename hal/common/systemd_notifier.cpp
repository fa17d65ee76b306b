#include "hal/common/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>

namespace taskrec::hal {

SystemdNotifier::SystemdNotifier() {
  std::uint64_t usec = 0;
  // > 0: systemd set WatchdogSec= for this process; the environment is left in place for child processes.
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_us_ = static_cast<long long>(usec);
}

void SystemdNotifier::ready(long long watchdog_us) {
  // Only a process systemd watches may change the interval; otherwise the message is READY=1 alone.
  if (watchdog_us > 0 && watchdog_us_ > 0) {
    if (sd_notifyf(0, "READY=1\nWATCHDOG_USEC=%lld", watchdog_us) < 0) {
      ++failures_;
      return;
    }
    watchdog_us_ = watchdog_us;
    return;
  }
  if (sd_notify(0, "READY=1") < 0) ++failures_;
}

void SystemdNotifier::watchdog() {
  if (sd_notify(0, "WATCHDOG=1") < 0) ++failures_;
}

void SystemdNotifier::stopping() {
  if (sd_notify(0, "STOPPING=1") < 0) ++failures_;
}

}  // namespace taskrec::hal

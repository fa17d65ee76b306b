#pragma once
// ServiceNotifier through libsystemd's sd_notify(): a no-op when the process was not started by systemd
// (no NOTIFY_SOCKET in the environment). The watchdog interval is read from WATCHDOG_USEC at construction
// (sd_watchdog_enabled), so the loop knows how often it must kick; ready() may replace it
// (WATCHDOG_USEC=, systemd 236 and later).
#include "hal/service_notifier.hpp"

namespace taskrec::hal {

class SystemdNotifier final : public ServiceNotifier {
 public:
  SystemdNotifier();
  void ready(long long watchdog_us) override;
  void watchdog() override;
  void stopping() override;
  long long watchdog_interval_us() const override { return watchdog_us_; }
  // Messages sd_notify() could not deliver (negative return), counted, never fatal.
  unsigned long failures() const { return failures_; }

 private:
  long long watchdog_us_ = 0;
  unsigned long failures_ = 0;
};

}  // namespace taskrec::hal

#pragma once
// The service manager's view of the runtime: "started", "still cycling", "stopping". Under systemd these
// are sd_notify() messages (READY=1, WATCHDOG=1, STOPPING=1) and a stalled loop, not merely a live process,
// trips the unit's watchdog, because only the loop's own cycles send WATCHDOG=1. Outside a service manager
// every call does nothing. No call allocates with operator new or blocks: a datagram to a local socket.
namespace taskrec::hal {

class ServiceNotifier {
 public:
  virtual ~ServiceNotifier() = default;
  // Start-up is done: the loop's buffers are allocated and its first cycle is about to run. A positive
  // `watchdog_us` replaces the manager's watchdog interval (the unit's WatchdogSec) from then on.
  virtual void ready(long long watchdog_us) = 0;
  // The loop completed cycles since the last call; sent at the rate the stage table gives.
  virtual void watchdog() = 0;
  // The run ends (end of stream, a signal, a fatal fault).
  virtual void stopping() = 0;
  // The interval in microseconds within which the manager expects watchdog(), or 0 when it expects none.
  virtual long long watchdog_interval_us() const = 0;
};

// Does nothing: a run from a terminal or a test.
class NullServiceNotifier final : public ServiceNotifier {
 public:
  void ready(long long) override {}
  void watchdog() override {}
  void stopping() override {}
  long long watchdog_interval_us() const override { return 0; }
};

}  // namespace taskrec::hal

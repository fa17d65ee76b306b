#pragma once
// The HAL's clocks: a virtual one for simulation and replay, the monotonic one for a Kinect, and the
// monotonic performance counter for stage timings.
#include <cstdint>

#include "hal/clock.hpp"

namespace taskrec::hal {

// Starts at 0 and moves only when the loop waits: runs are deterministic and as fast as the machine allows.
class VirtualClock final : public Clock {
 public:
  std::int64_t now_us() const override { return now_; }
  void wait_until(std::int64_t t_us) override {
    if (t_us > now_) now_ = t_us;
  }
  void resync(std::int64_t t_us) override { now_ = t_us; }

 private:
  std::int64_t now_ = 0;
};

// CLOCK_MONOTONIC in microseconds since the first call; wait_until sleeps.
class MonotonicClock final : public Clock {
 public:
  MonotonicClock();
  std::int64_t now_us() const override;
  void wait_until(std::int64_t t_us) override;

 private:
  std::int64_t origin_ns_;
};

// Virtual time paced to real time: the logic sees the same virtual microseconds as with VirtualClock (so a
// run gives the same events), and wait_until also sleeps until the monotonic clock has caught up. The
// simulator without --fast.
class PacedVirtualClock final : public Clock {
 public:
  PacedVirtualClock();
  std::int64_t now_us() const override { return now_; }
  void wait_until(std::int64_t t_us) override;
  // Moves the virtual time and the real-time origin together: the pacing goes on from here.
  void resync(std::int64_t t_us) override;

 private:
  std::int64_t now_ = 0;
  std::int64_t origin_ns_;
};

class MonotonicPerfCounter final : public PerfCounter {
 public:
  std::int64_t now_ns() const override;
};

std::int64_t monotonic_ns();

}  // namespace taskrec::hal

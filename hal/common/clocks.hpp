#pragma once
// The HAL's clocks: a virtual one for simulation and replay, the monotonic one for a Kinect, and the
// monotonic performance counter for stage timings.
#include <array>
#include <cstdint>

#include "hal/clock.hpp"

namespace taskrec::hal {

// How late each wait of a real-time clock woke, against the time it waited for: the cycle's jitter.
// Figures only (the summary, docs/reliability.md); 1 us bins up to 20 ms, fixed size.
class WakeStats {
 public:
  void add(std::int64_t late_ns);
  std::uint64_t count() const { return count_; }
  std::int64_t max_us() const { return max_ns_ / 1000; }
  // The smallest v (us) with at least p of the wake-ups at most v + 1 us late.
  std::int64_t percentile_us(double p) const;

 private:
  std::array<std::uint32_t, 20000> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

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
  const WakeStats& wake_stats() const { return wake_; }

 private:
  std::int64_t origin_ns_;
  WakeStats wake_;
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
  const WakeStats& wake_stats() const { return wake_; }

 private:
  std::int64_t now_ = 0;
  std::int64_t origin_ns_;
  WakeStats wake_;
};

class MonotonicPerfCounter final : public PerfCounter {
 public:
  std::int64_t now_ns() const override;
};

std::int64_t monotonic_ns();

}  // namespace taskrec::hal

#include "hal/common/clocks.hpp"

#include <cerrno>
#include <ctime>

namespace taskrec::hal {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void WakeStats::add(std::int64_t late_ns) {
  if (late_ns < 0) late_ns = 0;
  const auto us = static_cast<std::size_t>(late_ns / 1000);
  ++bins_[us < bins_.size() ? us : bins_.size() - 1];
  ++count_;
  if (late_ns > max_ns_) max_ns_ = late_ns;
}

std::int64_t WakeStats::percentile_us(double p) const {
  const auto need = static_cast<std::uint64_t>(p * static_cast<double>(count_) + 0.999999);
  std::uint64_t seen = 0;
  for (std::size_t k = 0; k < bins_.size(); ++k) {
    seen += bins_[k];
    if (seen >= need && seen > 0) return k + 1 == bins_.size() ? max_us() : static_cast<std::int64_t>(k);
  }
  return max_us();
}

namespace {

// Sleeps until `target_ns` on the monotonic clock; returns how late it woke (0 when it was already past).
std::int64_t sleep_until_ns(std::int64_t target_ns) {
  if (monotonic_ns() >= target_ns) return -1;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(target_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(target_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  return monotonic_ns() - target_ns;
}

}  // namespace

MonotonicClock::MonotonicClock() : origin_ns_(monotonic_ns()) {}

std::int64_t MonotonicClock::now_us() const { return (monotonic_ns() - origin_ns_) / 1000; }

void MonotonicClock::wait_until(std::int64_t t_us) {
  // A wait that had nothing to wait for (the cycle ran late) is not a wake-up: an overrun, counted elsewhere.
  if (const std::int64_t late = sleep_until_ns(origin_ns_ + t_us * 1000); late >= 0) wake_.add(late);
}

PacedVirtualClock::PacedVirtualClock() : origin_ns_(monotonic_ns()) {}

void PacedVirtualClock::wait_until(std::int64_t t_us) {
  if (t_us > now_) now_ = t_us;
  if (const std::int64_t late = sleep_until_ns(origin_ns_ + now_ * 1000); late >= 0) wake_.add(late);
}

void PacedVirtualClock::resync(std::int64_t t_us) {
  origin_ns_ -= (t_us - now_) * 1000;
  now_ = t_us;
}

std::int64_t MonotonicPerfCounter::now_ns() const { return monotonic_ns(); }

}  // namespace taskrec::hal

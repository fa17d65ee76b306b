#include "hal/common/clocks.hpp"

#include <cerrno>
#include <ctime>

namespace taskrec::hal {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

MonotonicClock::MonotonicClock() : origin_ns_(monotonic_ns()) {}

std::int64_t MonotonicClock::now_us() const { return (monotonic_ns() - origin_ns_) / 1000; }

void MonotonicClock::wait_until(std::int64_t t_us) {
  const std::int64_t target_ns = origin_ns_ + t_us * 1000;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(target_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(target_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

PacedVirtualClock::PacedVirtualClock() : origin_ns_(monotonic_ns()) {}

void PacedVirtualClock::wait_until(std::int64_t t_us) {
  if (t_us > now_) now_ = t_us;
  const std::int64_t target_ns = origin_ns_ + now_ * 1000;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(target_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(target_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void PacedVirtualClock::resync(std::int64_t t_us) {
  origin_ns_ -= (t_us - now_) * 1000;
  now_ = t_us;
}

std::int64_t MonotonicPerfCounter::now_ns() const { return monotonic_ns(); }

}  // namespace taskrec::hal

#include "firmware_like/app/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include "hal/common/clocks.hpp"

namespace taskrec::app {

namespace {

// Touches `kib` of stack below this frame, so that its pages are resident (and, after mlockall, locked)
// before the loop needs them. The volatile writes keep the compiler from removing the touch.
void prefault_stack(std::uint32_t kib) {
  constexpr std::size_t kChunk = 16 * 1024;
  volatile unsigned char chunk[kChunk];
  for (std::size_t k = 0; k < kChunk; k += 4096) chunk[k] = 0;
  if (kib > kChunk / 1024) prefault_stack(kib - static_cast<std::uint32_t>(kChunk / 1024));
  chunk[0] = chunk[kChunk - 1];
}

void note(RealtimeResult& r, const char* what, const char* permission, int err) {
  r.ok = false;
  r.report.append("taskrec: realtime: ").append(what).append(" failed (").append(std::strerror(err)).append(
      "): needs ").append(permission).append("; the run goes on without it\n");
}

}  // namespace

RealtimeResult apply_realtime(const io::RuntimeConfig::Realtime& s) {
  RealtimeResult r;
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) r.applied.append("memory locked");
  else note(r, "mlockall(MCL_CURRENT | MCL_FUTURE)", "CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK (ulimit -l)", errno);
  prefault_stack(s.stack_prefault_kib);
  r.applied.append(r.applied.empty() ? "" : ", ").append(std::to_string(s.stack_prefault_kib)).append(" KiB stack prefaulted");
  sched_param p{};
  p.sched_priority = s.priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &p) == 0) r.applied.append(", SCHED_FIFO ").append(std::to_string(s.priority));
  else note(r, "sched_setscheduler(SCHED_FIFO)", "CAP_SYS_NICE or RLIMIT_RTPRIO (ulimit -r) of at least the priority", errno);
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(s.cpu), &set);
    if (::sched_setaffinity(0, sizeof set, &set) == 0) r.applied.append(", on CPU ").append(std::to_string(s.cpu));
    else note(r, "sched_setaffinity", "a CPU this process may run on (see taskset -p)", errno);
  }
  return r;
}

void report_wake_lateness(std::ostream& out, const hal::Clock& clock) {
  const hal::WakeStats* wake = nullptr;
  if (const auto* c = dynamic_cast<const hal::PacedVirtualClock*>(&clock)) wake = &c->wake_stats();
  if (const auto* c = dynamic_cast<const hal::MonotonicClock*>(&clock)) wake = &c->wake_stats();
  if (!wake || wake->count() == 0) return;
  out << "  wake-up lateness p50 " << wake->percentile_us(0.5) << " us, p99 " << wake->percentile_us(0.99)
      << " us, p99.9 " << wake->percentile_us(0.999) << " us, max " << wake->max_us() << " us over " << wake->count()
      << " waits\n";
}

}  // namespace taskrec::app

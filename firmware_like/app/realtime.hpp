#pragma once
// The real-time mode of the binary (`realtime:` in the runtime configuration, or --realtime): what it asks
// of the OS before the loop starts, so that a cycle is neither paged out nor preempted by ordinary work.
// An OS facility of the app, never of the loop.
#include <ostream>
#include <string>

#include "firmware_like/io/runtime_config.hpp"
#include "hal/clock.hpp"

namespace taskrec::app {

struct RealtimeResult {
  bool ok = true;          // every part applied
  std::string report;      // one line per part that could not be applied, naming the permission
  std::string applied;     // what was applied, for the summary
};

// mlockall(MCL_CURRENT | MCL_FUTURE), the stack touched for `stack_prefault_kib`, SCHED_FIFO at
// `priority`, and the CPU affinity when `cpu` >= 0. Each part that fails is reported and skipped.
RealtimeResult apply_realtime(const io::RuntimeConfig::Realtime& settings);

// The summary's line of how late a paced clock's waits woke (the cycle jitter); nothing for a virtual clock.
void report_wake_lateness(std::ostream& out, const hal::Clock& clock);

}  // namespace taskrec::app

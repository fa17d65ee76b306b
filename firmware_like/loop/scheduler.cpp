#include "firmware_like/loop/scheduler.hpp"

namespace taskrec::loop {

bool Scheduler::add(const char* name, Stage* stage, std::uint32_t divider, std::uint32_t offset,
                    std::uint32_t budget_us, bool enabled) {
  if (count_ >= rows_.size() || divider == 0 || offset >= divider) return false;
  Row& r = rows_[count_++];
  r.stage = stage;
  r.report.name = name;
  r.report.divider = divider;
  r.report.offset = offset;
  r.report.enabled = enabled && stage != nullptr;
  r.report.timing.allocate(budget_us);
  return true;
}

void Scheduler::run(CycleData& c, const hal::PerfCounter& perf) {
  for (std::size_t k = 0; k < count_; ++k) {
    Row& r = rows_[k];
    r.report.last_ns = 0;
  }
  for (std::size_t k = 0; k < count_; ++k) {
    Row& r = rows_[k];
    if (!r.report.enabled || c.cycle % r.report.divider != r.report.offset) continue;
    const std::int64_t t0 = perf.now_ns();
    r.stage->run(c);
    r.report.last_ns = perf.now_ns() - t0;
    r.report.timing.add(r.report.last_ns);
    if (c.ended) break;
  }
}

bool Scheduler::enabled(const Stage* stage) const {
  for (std::size_t k = 0; k < count_; ++k) {
    if (rows_[k].stage == stage) return rows_[k].report.enabled;
  }
  return false;
}

std::uint64_t Scheduler::overruns() const {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < count_; ++k) n += rows_[k].report.timing.overruns();
  return n;
}

}  // namespace taskrec::loop

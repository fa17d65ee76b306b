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

bool Scheduler::add_after(const char* name, Stage* stage, std::size_t first, std::uint32_t offset,
                          std::uint32_t budget_us, bool enabled) {
  if (first >= count_ || rows_[first].first != kNone || offset == 0) return false;
  if (!add(name, stage, 1, 0, budget_us, enabled && rows_[first].report.enabled)) return false;
  Row& r = rows_[count_ - 1];
  r.first = first;
  r.report.offset = offset;
  if (offset > rows_[first].last_offset) rows_[first].last_offset = offset;
  return true;
}

std::size_t Scheduler::find(const Stage* stage) const {
  for (std::size_t k = 0; k < count_; ++k) {
    if (rows_[k].stage == stage) return k;
  }
  return count_;
}

bool Scheduler::due(const Row& r, std::uint64_t cycle) const {
  if (r.first != kNone) {
    const Row& f = rows_[r.first];
    return f.began && cycle == f.began_at + r.report.offset;
  }
  // A sequence in progress: its first row waits for the last continuation.
  if (r.began && cycle <= r.began_at + r.last_offset) return false;
  return cycle % r.report.divider == r.report.offset;
}

void Scheduler::run(CycleData& c, const hal::PerfCounter& perf) {
  for (std::size_t k = 0; k < count_; ++k) {
    Row& r = rows_[k];
    r.report.last_ns = 0;
  }
  for (std::size_t k = 0; k < count_; ++k) {
    Row& r = rows_[k];
    if (!r.report.enabled || !due(r, c.cycle)) continue;
    const std::int64_t t0 = perf.now_ns();
    r.stage->run(c);
    r.report.last_ns = perf.now_ns() - t0;
    r.report.timing.add(r.report.last_ns);
    if (r.last_offset > 0 && r.stage->began()) {
      r.began = true;
      r.began_at = c.cycle;
    }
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

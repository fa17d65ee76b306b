#pragma once
// The loop's scheduler (in the manner of ArduPilot's AP_Scheduler and F Prime's rate groups): a table that
// is pure data, one row per stage {name, stage, divider, offset, budget_us} in the configuration's order.
// Each cycle it runs the rows due (cycle % divider == offset), times every run with the HAL's performance
// counter and counts the runs longer than their budget (overruns). Work split over cycles is a sequence: a
// row whose stage began it (Stage::began()) is followed by its continuation rows (`after` it) `offset`
// cycles later, and is not run itself until the last of them has run. It knows nothing of what the stages
// do.
// Unlike ArduPilot it never skips a stage for lack of time: a replay's events must not depend on the
// machine's speed.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "firmware_like/events/json_writer.hpp"
#include "firmware_like/loop/cycle.hpp"
#include "firmware_like/loop/timing.hpp"
#include "hal/clock.hpp"

namespace taskrec::loop {

// A stage: owns its state; its own init() (each needs different parts of the HAL and the configuration);
// run() once per due cycle, reading and writing the cycle's data; report() writes its own counts into its
// row of the `stats` event's `stages`, after the scheduler's timing of that row (loop/runtime_stats.cpp).
class Stage {
 public:
  virtual ~Stage() = default;
  virtual void run(CycleData& cycle) = 0;
  // The stage's own fields of its `stats` row (keys and values; the row's object is open). None by default.
  virtual void report(events::JsonWriter& w) const { (void)w; }
  // True when the last run began work that the stage's continuation rows carry on in later cycles.
  virtual bool began() const { return false; }
};

struct StageReport {
  const char* name = "";
  std::uint32_t divider = 1;
  std::uint32_t offset = 0;
  bool enabled = false;
  TimingStats timing;
  std::int64_t last_ns = 0;  // the time of its run in the last cycle, 0 when it was not due
};

class Scheduler {
 public:
  // Appends a row; false when the table is full (kMaxStages) or `offset` is not below `divider`.
  bool add(const char* name, Stage* stage, std::uint32_t divider, std::uint32_t offset, std::uint32_t budget_us,
           bool enabled);
  // Appends a continuation of row `first` (an earlier row), run `offset` (>= 1) cycles after each cycle in
  // which `first`'s stage began a sequence. false when the table is full or `first` is not a row above.
  bool add_after(const char* name, Stage* stage, std::size_t first, std::uint32_t offset, std::uint32_t budget_us,
                 bool enabled);
  // The row bound to `stage`, or size() when none.
  std::size_t find(const Stage* stage) const;
  // Runs the rows due in cycle `cycle` in order, timed; stops after a row that ends the stream.
  void run(CycleData& cycle, const hal::PerfCounter& perf);
  std::size_t size() const { return count_; }
  const StageReport& row(std::size_t k) const { return rows_[k].report; }
  const Stage* stage(std::size_t k) const { return rows_[k].stage; }
  // Whether the table has an enabled row bound to `stage`.
  bool enabled(const Stage* stage) const;
  std::uint64_t overruns() const;

 private:
  struct Row {
    StageReport report;
    Stage* stage = nullptr;
    std::size_t first = kNone;    // a continuation: the row that begins its sequence
    std::uint32_t last_offset = 0;  // a sequence's first row: its last continuation's offset
    bool began = false;           // a sequence's first row: its stage began one at cycle began_at
    std::uint64_t began_at = 0;
  };
  static constexpr std::size_t kNone = ~std::size_t{0};
  bool due(const Row& r, std::uint64_t cycle) const;
  std::array<Row, capacity::kMaxStages> rows_{};
  std::size_t count_ = 0;
};

}  // namespace taskrec::loop

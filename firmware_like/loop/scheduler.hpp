#pragma once
// The loop's scheduler (in the manner of ArduPilot's AP_Scheduler and F Prime's rate groups): a table that
// is pure data, one row per stage {name, stage, divider, offset, budget_us} in the configuration's order.
// Each cycle it runs the rows due (cycle % divider == offset), times every run with the HAL's performance
// counter and counts the runs longer than their budget (overruns). It knows nothing of what the stages do.
// Unlike ArduPilot it never skips a stage for lack of time: a replay's events must not depend on the
// machine's speed.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "firmware_like/loop/cycle.hpp"
#include "firmware_like/loop/timing.hpp"
#include "hal/clock.hpp"

namespace taskrec::loop {

// A stage: owns its state; its own init() (each needs different parts of the HAL and the configuration);
// run() once per due cycle, reading and writing the cycle's data. What the `stats` event reports of the
// stages is the scheduler's timing of each row, CycleData's counts, the task DBN's summary and the scoring
// (loop/runtime_stats.cpp).
class Stage {
 public:
  virtual ~Stage() = default;
  virtual void run(CycleData& cycle) = 0;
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
  // Runs the rows due in cycle `cycle` in order, timed; stops after a row that ends the stream.
  void run(CycleData& cycle, const hal::PerfCounter& perf);
  std::size_t size() const { return count_; }
  const StageReport& row(std::size_t k) const { return rows_[k].report; }
  // Whether the table has an enabled row bound to `stage`.
  bool enabled(const Stage* stage) const;
  std::uint64_t overruns() const;

 private:
  struct Row {
    StageReport report;
    Stage* stage = nullptr;
  };
  std::array<Row, capacity::kMaxStages> rows_{};
  std::size_t count_ = 0;
};

}  // namespace taskrec::loop

// The `stats` event, the last of a run: the loop's counts and timings, the stages' table (each row the
// scheduler's timing and the stage's own report()) and the task DBN's summary.
#include <algorithm>
#include <cmath>

#include "firmware_like/loop/runtime.hpp"
#include "firmware_like/loop/runtime_stages.hpp"

namespace taskrec::loop {

namespace {

void write_stage(events::JsonWriter& w, const StageReport& s, const Stage* stage, double total_ns) {
  w.key(s.name);
  w.begin_object();
  w.key("enabled");
  w.boolean(s.enabled);
  w.key("divider");
  w.integer(s.divider);
  w.key("budget_us");
  w.integer(s.timing.budget_us());
  w.key("runs");
  w.integer(static_cast<long long>(s.timing.count()));
  w.key("overruns");
  w.integer(static_cast<long long>(s.timing.overruns()));
  w.key("p50_us");
  w.integer(s.timing.percentile(0.5));
  w.key("p99_us");
  w.integer(s.timing.percentile(0.99));
  w.key("max_us");
  w.number(std::round(s.timing.max_us() * 10) / 10);
  w.key("share");
  w.number(total_ns > 0 ? std::round(static_cast<double>(s.timing.sum_ns()) / total_ns * 1000) / 1000 : 0.0);
  if (stage) stage->report(w);
  w.end_object();
}

}  // namespace

void Runtime::write_stats(double wall_s) {
  events::JsonWriter& w = log_.writer();
  events::begin_event(w, "stats", log_.seq());
  w.key("hal");
  w.string(options_.hal_name);
  w.key("perception");
  w.string(perception());
  w.key("cycles");
  w.integer(static_cast<long long>(cycle_));
  w.key("frames");
  w.integer(static_cast<long long>(frames()));
  w.key("faults");
  w.integer(static_cast<long long>(faults_total()));
  w.key("fault_counts");
  w.begin_object();
  for (std::size_t k = 0; k < log_.counts().size(); ++k) {
    if (log_.counts()[k] == 0) continue;
    w.key(kFaultNames[k]);
    w.integer(static_cast<long long>(log_.counts()[k]));
  }
  w.end_object();
  w.key("overruns");
  w.integer(static_cast<long long>(overruns_total()));
  w.key("allocations_after_start");
  const long long allocs = allocations_after_start();
  if (allocs >= 0) w.integer(allocs);
  else w.null();
  w.key("cycle_us");
  w.begin_object();
  w.key("p50");
  w.integer(cycle_timing_.percentile(0.5));
  w.key("p99");
  w.integer(cycle_timing_.percentile(0.99));
  w.key("max");
  w.number(std::round(cycle_timing_.max_us() * 10) / 10);
  w.key("mean");
  w.number(std::round(cycle_timing_.mean_us() * 10) / 10);
  w.end_object();
  w.key("load");
  w.begin_object();
  w.key("mean");
  w.number(std::round(cycle_timing_.mean_us() / static_cast<double>(config_.frame_period_us) * 1000) / 1000);
  w.key("max");
  w.number(static_cast<double>(load_max_permille_) / 1000.0);
  w.end_object();
  w.key("stages");
  w.begin_object();
  const double total = static_cast<double>(cycle_timing_.sum_ns());
  for (std::size_t k = 0; k < scheduler_.size(); ++k) write_stage(w, scheduler_.row(k), scheduler_.stage(k), total);
  w.end_object();
  const DbnSummary& d = dbn();
  if (d.active) {
    const auto task_name = [&](long t) {
      if (t >= 0) w.string(model_->task_names[static_cast<std::size_t>(t)]);
      else w.null();
    };
    w.key("task");
    w.begin_object();
    w.key("slices");
    w.integer(static_cast<long long>(d.slices));
    w.key("recognized");
    task_name(d.recognized);
    w.key("first_recognized");
    task_name(d.first_recognized);
    w.key("first_slice");
    w.integer(static_cast<long long>(d.first_slice));
    w.end_object();
  }
  w.key("events");
  w.integer(log_.seq() + 1);
  // Lines a datagram sink dropped because its receiver could not take them (docs/deploy.md).
  w.key("events_dropped");
  w.integer(static_cast<long long>(log_.dropped()));
  w.key("wall_s");
  w.number(std::round(wall_s * 1000) / 1000);
  w.end_object();
  log_.send();
}

}  // namespace taskrec::loop

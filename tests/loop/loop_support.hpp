#pragma once
// Running the loop in tests: a simulator or a replay, events into memory.
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware_like/app/taskrec_app.hpp"
#include "firmware_like/loop/runtime.hpp"
#include "hal/common/clocks.hpp"
#include "hal/common/event_sinks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tests/hal/test_support.hpp"

namespace taskrec::testing {

// The `taskrec` binary's body with these arguments: its exit code, what it printed on stdout and stderr.
inline int run_app(const std::vector<std::string>& args, std::string& out, std::string& err) {
  std::ostringstream o, e;
  const int rc = app::run_taskrec(args, o, e, nullptr);
  out = o.str();
  err = e.str();
  return rc;
}

inline io::ModelConfig& kitchen_model() {
  static io::ModelConfig model = [] {
    io::ModelConfig m;
    std::string error;
    REQUIRE_MESSAGE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", m, error), error);
    return m;
  }();
  return model;
}

struct LoopRun {
  std::string events;
  std::uint64_t cycles = 0, frames = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(loop::Fault::kCount)> faults{};
  long long allocations_after_start = -1;
  std::uint64_t overruns = 0;
};

inline void collect(const loop::Runtime& rt, const hal::MemoryEventSink& sink, LoopRun& out) {
  out.events = sink.text();
  out.cycles = rt.cycles();
  out.frames = rt.frames();
  for (std::size_t k = 0; k < out.faults.size(); ++k) out.faults[k] = rt.fault_count(static_cast<loop::Fault>(k));
  out.allocations_after_start = rt.allocations_after_start();
  out.overruns = rt.overruns_total();
}

inline LoopRun run_sim(const hal::sim::Scenario& scenario, const std::string& record_dir = "",
                       std::size_t (*allocations)() = nullptr, const io::RuntimeConfig& config = oracle_config()) {
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::MemoryEventSink sink(8 << 20);
  hal::RecordingWriter recorder;
  loop::HalSet set{&sim, &sim, &sim, &clock, &perf, &sink, nullptr};
  if (!record_dir.empty()) {
    hal::RecordingInfo info;
    for (std::size_t k = 0; k < sim.object_count(); ++k) info.objects.push_back(sim.object_name(k));
    std::string error;
    REQUIRE_MESSAGE(recorder.open(record_dir, info, error), error);
    set.recorder = &recorder;
  }
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.allocation_count = allocations;
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, &kitchen_model(), set, ro, error), error);
  rt.start();
  rt.run();
  rt.finish(0.0);
  recorder.close();
  LoopRun out;
  collect(rt, sink, out);
  return out;
}

inline LoopRun run_replay(const std::string& dir, std::size_t (*allocations)() = nullptr,
                          const io::RuntimeConfig& config = oracle_config()) {
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  hal::ReplayRecording replay(dir, config.kinect, &clock, config.time_jump_us);
  REQUIRE_MESSAGE(replay.open() == hal::HalStatus::kOk, replay.last_error());
  hal::MemoryEventSink sink(8 << 20);
  loop::HalSet set{&replay, replay.has_skeleton() ? &replay : nullptr, replay.has_truth() ? &replay : nullptr,
                   &clock, &perf, &sink, nullptr};
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.allocation_count = allocations;
  ro.hal_name = "replay";
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, &kitchen_model(), set, ro, error), error);
  rt.start();
  rt.run();
  rt.finish(0.0);
  LoopRun out;
  collect(rt, sink, out);
  return out;
}

// Records `frames` frames of the short scenario into `dir`, its times shifted by `time_offset_us`
// (fakenect paces from the recorded times and ignores a gap that starts at time zero).
// A stall of `stall_us` before frame `stall_at` when stall_us > 0.
inline void record_sim(const std::string& dir, std::size_t frames, bool with_streams,
                       std::int64_t time_offset_us = 0, std::size_t stall_at = 0, std::int64_t stall_us = 0) {
  SimRecording r;
  r.frames = frames;
  r.with_streams = with_streams;
  r.time_offset_us = time_offset_us;
  r.stall_at = stall_at;
  r.stall_us = stall_us;
  record_sim(dir, r);
}

// The loop on one camera alone (no skeleton, truth or model) for `cycles` cycles on a virtual clock.
struct CameraRun {
  hal::MemoryEventSink sink{1 << 20};
  hal::VirtualClock clock;
  hal::MonotonicPerfCounter perf;
  loop::Runtime rt;
  CameraRun(hal::RgbdCamera& camera, std::uint64_t cycles) {
    loop::HalSet set{&camera, nullptr, nullptr, &clock, &perf, &sink, nullptr};
    loop::RuntimeOptions ro;
    ro.max_cycles = cycles;
    std::string error;
    REQUIRE_MESSAGE(rt.init(oracle_config(), nullptr, set, ro, error), error);
    rt.start();
    rt.run();
    rt.finish(0.0);
  }
};

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

// The events without the final `stats` line (which holds measured timings, different every run).
inline std::string without_stats(const std::string& text) {
  auto ls = lines(text);
  REQUIRE(!ls.empty());
  REQUIRE(ls.back().rfind("{\"type\":\"stats\"", 0) == 0);
  ls.pop_back();
  std::string out;
  for (const auto& l : ls) out.append(l).append("\n");
  return out;
}

// Every line carries "seq":k for k = 0, 1, 2, ... in order.
inline void check_seq(const std::string& text) {
  const auto ls = lines(text);
  for (std::size_t k = 0; k < ls.size(); ++k) {
    const std::string want = "\"seq\":" + std::to_string(k) + ",";
    REQUIRE_MESSAGE(ls[k].find(want) != std::string::npos, "line ", k, " lacks ", want, ": ", ls[k].substr(0, 120));
  }
}

inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace taskrec::testing

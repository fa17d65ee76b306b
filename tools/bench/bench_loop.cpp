// The `loop` suite: the simulator's render time per 640x480 frame, the loop's cycle time with an empty
// stage table (the scheduler's own cost) and with the stages that exist, and replay speed. Figures only.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/loop/runtime.hpp"
#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tools/bench/bench.hpp"

namespace taskrec::bench {

namespace {

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double wall_us() { return static_cast<double>(hal::monotonic_ns()) * 1e-3; }

struct Figures {
  double p50 = 0, p99 = 0, max = 0, mean = 0;
};

Figures figures(std::vector<double> v) {
  Figures f;
  if (v.empty()) return f;
  std::sort(v.begin(), v.end());
  f.p50 = v[v.size() / 2];
  f.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
  f.max = v.back();
  double s = 0;
  for (double x : v) s += x;
  f.mean = s / static_cast<double>(v.size());
  return f;
}

struct NullSink final : hal::EventSink {
  bool write_line(std::string_view) override { return true; }
  bool flush() override { return true; }
};

Figures figures(const loop::TimingStats& c) {
  Figures f;
  f.p50 = static_cast<double>(c.percentile(0.5));
  f.p99 = static_cast<double>(c.percentile(0.99));
  f.max = c.max_us();
  f.mean = c.mean_us();
  return f;
}

void line(const Options& o, const char* name, const Figures& wall, const Figures* cpu, const char* note) {
  if (o.json) {
    std::printf("{\"suite\":\"loop\",\"case\":\"%s\",\"wall_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f,\"mean\":%.1f}",
                name, wall.p50, wall.p99, wall.max, wall.mean);
    if (cpu) std::printf(",\"cpu_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f}", cpu->p50, cpu->p99, cpu->max);
    std::printf("}\n");
  } else {
    std::printf("%-34s wall p50 %9.1f us  p99 %9.1f us  max %9.1f us", name, wall.p50, wall.p99, wall.max);
    if (cpu) std::printf("  | cpu p50 %8.1f us  p99 %8.1f us", cpu->p50, cpu->p99);
    std::printf("  %s\n", note);
  }
}

// Runs the loop to the end of its stream; returns the wall time in seconds.
double run_whole(loop::Runtime& rt, const io::RuntimeConfig& config, const io::ModelConfig& model,
                 const loop::HalSet& set) {
  loop::RuntimeOptions ro;
  ro.allocation_count = &allocation_count;
  std::string error;
  if (!rt.init(config, &model, set, ro, error)) throw std::runtime_error(error);
  rt.start();
  const double t0 = wall_us();
  rt.run();
  const double wall_s = (wall_us() - t0) * 1e-6;
  rt.finish(wall_s);
  return wall_s;
}

}  // namespace

int run_loop(const Options& o) {
  const std::string root = TASKREC_SOURCE_DIR;
  io::RuntimeConfig config;
  std::string error;
  if (!io::load_runtime_config(root + "/config/runtime.yaml", config, error)) throw std::runtime_error(error);
  hal::sim::Scenario scenario;
  if (!io::load_scenario(root + "/config/scenarios/prepare_tea_2.yaml", scenario, error))
    throw std::runtime_error(error);
  io::ModelConfig model;
  if (!io::load_model_config(config.model, model, error)) throw std::runtime_error(error);
  hal::MonotonicPerfCounter perf;

  // 1. Render: one frame of the simulated kitchen (scene, sensor model, conversion to mm).
  {
    hal::VirtualClock clock;
    hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
    if (sim.open() != hal::HalStatus::kOk) throw std::runtime_error(sim.last_error());
    hal::FrameBuffers buffers;
    buffers.allocate();
    hal::RgbdFrame frame = buffers.view();
    std::vector<double> wall, cpu;
    const std::uint64_t frames = std::min<std::uint64_t>(sim.total_frames(),
                                                         static_cast<std::uint64_t>(300 * std::max(0.2, o.seconds / 0.25)));
    wall.reserve(frames);
    cpu.reserve(frames);
    const std::size_t allocations = allocation_count();
    for (std::uint64_t k = 0; k < frames; ++k) {
      clock.wait_until(static_cast<std::int64_t>(k) * config.frame_period_us);
      const double w0 = wall_us(), c0 = thread_cpu_us();
      sim.grab(frame);
      cpu.push_back(thread_cpu_us() - c0);
      wall.push_back(wall_us() - w0);
    }
    const std::size_t render_allocations = allocation_count() - allocations;
    const auto wf = figures(wall), cf = figures(cpu);
    char note[96];
    std::snprintf(note, sizeof note, "(%llu frames, %zu allocations)", static_cast<unsigned long long>(frames),
                  render_allocations);
    line(o, "sim_render_640x480", wf, &cf, note);
  }
  // 2. The loop with an empty stage table: waiting on the virtual clock, timing, bookkeeping.
  {
    io::RuntimeConfig empty = config;
    empty.stages.clear();
    hal::VirtualClock clock;
    NullSink sink;
    loop::HalSet set;
    set.clock = &clock;
    set.perf = &perf;
    set.sink = &sink;
    loop::Runtime rt;
    loop::RuntimeOptions ro;
    ro.max_cycles = 200000;
    ro.allocation_count = &allocation_count;
    if (!rt.init(empty, nullptr, set, ro, error)) throw std::runtime_error(error);
    rt.start();
    const double t0 = wall_us();
    rt.run();
    const double per = (wall_us() - t0) / static_cast<double>(rt.cycles());
    Figures f;
    f.p50 = f.p99 = f.max = f.mean = per;
    char note[128];
    std::snprintf(note, sizeof note, "(mean over %llu cycles; %lld allocations after start)",
                  static_cast<unsigned long long>(rt.cycles()), rt.allocations_after_start());
    if (o.json) {
      std::printf("{\"suite\":\"loop\",\"case\":\"empty_stage_table\",\"ns_per_cycle\":%.1f,\"allocations_after_start\":%lld}\n",
                  per * 1000, rt.allocations_after_start());
    } else {
      std::printf("%-34s %.1f ns per cycle %s\n", "loop_empty_stage_table", per * 1000, note);
    }
  }
  // 3. The loop with every existing stage on a whole scenario, --fast, recording to a temporary folder.
  const auto dir = std::filesystem::temp_directory_path() / ("taskrec-bench-loop-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  {
    hal::VirtualClock clock;
    hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
    if (sim.open() != hal::HalStatus::kOk) throw std::runtime_error(sim.last_error());
    hal::RecordingWriter recorder;
    hal::RecordingInfo info;
    for (std::size_t k = 0; k < sim.object_count(); ++k) info.objects.push_back(sim.object_name(k));
    if (!recorder.open(dir.string(), info, error)) throw std::runtime_error(error);
    for (int with_record = 0; with_record < 2; ++with_record) {
      hal::VirtualClock c2;
      hal::SimKitchen s2(scenario, config.kinect, c2, config.frame_period_us, io::sim_layout(config));
      s2.open();
      NullSink sink;
      loop::HalSet set{&s2, &s2, &s2, &c2, &perf, &sink, with_record ? &recorder : nullptr};
      loop::Runtime rt;
      const double wall_s = run_whole(rt, config, model, set);
      const Figures f = figures(rt.cycle_timing());
      char note[160];
      std::snprintf(note, sizeof note, "(%llu cycles, %.0f cycles/s, %llu overruns, %lld allocations after start)",
                    static_cast<unsigned long long>(rt.cycles()), static_cast<double>(rt.cycles()) / wall_s,
                    static_cast<unsigned long long>(rt.overruns_total()), rt.allocations_after_start());
      line(o, with_record ? "loop_all_stages_with_record" : "loop_all_stages", f, nullptr, note);
      for (std::size_t k = 0; k < rt.stage_count() && !o.json; ++k) {
        const auto& s = rt.stage(k);
        if (!s.enabled) continue;
        std::printf("    stage %-20s p50 %6lld us  p99 %6lld us  max %8.1f us  budget %6u us\n", s.name,
                    static_cast<long long>(s.timing.percentile(0.5)), static_cast<long long>(s.timing.percentile(0.99)),
                    s.timing.max_us(), s.timing.budget_us());
      }
    }
    recorder.close();
  }
  // 4. Replay of that recording through the loop, --fast.
  {
    hal::VirtualClock clock;
    hal::ReplayRecording replay(dir.string(), config.kinect, &clock, config.time_jump_us);
    if (replay.open() != hal::HalStatus::kOk) throw std::runtime_error(replay.last_error());
    NullSink sink;
    loop::HalSet set{&replay, &replay, &replay, &clock, &perf, &sink, nullptr};
    loop::Runtime rt;
    const double wall_s = run_whole(rt, config, model, set);
    const Figures f = figures(rt.cycle_timing());
    char note[160];
    std::snprintf(note, sizeof note, "(%llu frames, %.0f frames/s, %lld allocations after start)",
                  static_cast<unsigned long long>(rt.frames()), static_cast<double>(rt.frames()) / wall_s,
                  rt.allocations_after_start());
    line(o, "replay_all_stages", f, nullptr, note);
  }
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace taskrec::bench

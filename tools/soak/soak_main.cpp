// taskrec-soak: the loop for an hour of stream (108,000 frames at 30 Hz) as fast as the machine allows:
// the four scenarios of config/scenarios/ in turn, each with HAL faults injected at set places (dropped
// frames, a frozen timestamp, zero depth, out-of-range disparity, NaN joints, a device that vanishes for
// five frames and returns), and at the end a recording of one faulted scenario, truncated, replayed. Prints
// each property with its figures and PASS or FAIL; exit status 1 when any fails (2: bad options).
//   taskrec-soak [--frames N] [--config FILE]                        (default 108000 frames)
// docs/reliability.md records a run of the hour and the CI's five minutes (9,000 frames).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/loop/runtime.hpp"
#include "hal/common/clocks.hpp"
#include "hal/common/event_sinks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tools/common/cli_args.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

using namespace taskrec;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kFaults = static_cast<std::size_t>(loop::Fault::kCount);
using Counts = std::array<std::uint64_t, kFaults>;
std::size_t index(loop::Fault f) { return static_cast<std::size_t>(f); }

// The process's peak resident set (VmHWM), in KiB.
long peak_rss_kib() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// What the loop must count for one injected fault.
void add_expected(const hal::sim::InjectedFault& x, Counts& expected) {
  using K = hal::sim::FaultKind;
  switch (x.kind) {
    case K::kDrop: expected[index(loop::Fault::kFrameMissing)] += x.frames; break;
    case K::kFreezeTimestamp: ++expected[index(loop::Fault::kFrozenTimestamp)]; break;
    case K::kZeroDepth: ++expected[index(loop::Fault::kZeroDepth)]; break;
    case K::kOutOfRange: ++expected[index(loop::Fault::kDepthOutOfRange)]; break;
    case K::kNanSkeleton: ++expected[index(loop::Fault::kSkeletonInvalid)]; break;
    case K::kVanish:
      expected[index(loop::Fault::kDeviceLost)] += x.frames;
      ++expected[index(loop::Fault::kStalled)];  // 5 silent frames = 167 ms > the 100 ms watchdog
      break;
  }
}

// Injects a fault every 90 frames from frame 60, the kinds in turn (a drop of 2 frames, a vanished device
// of 5).
void inject(hal::sim::Scenario& s) {
  using K = hal::sim::FaultKind;
  const K kinds[] = {K::kDrop, K::kFreezeTimestamp, K::kZeroDepth, K::kOutOfRange, K::kNanSkeleton, K::kVanish};
  s.faults = 0;
  const std::uint64_t total = s.total_frames();
  for (std::uint64_t f = 60, k = 0; f + 40 < total && s.faults < s.fault.size(); f += 90, ++k) {
    hal::sim::InjectedFault& x = s.fault[s.faults++];
    x.frame = f;
    x.kind = kinds[k % 6];
    x.frames = x.kind == K::kDrop ? 2 : x.kind == K::kVanish ? 5 : 1;
  }
}

// The stream-fault kinds the soak checks exactly (injected or not: those not injected must be 0).
const loop::Fault kChecked[] = {loop::Fault::kFrameMissing,  loop::Fault::kFrameGap,        loop::Fault::kStalled,
                                loop::Fault::kDeviceLost,    loop::Fault::kCorruptFile,     loop::Fault::kMissingFile,
                                loop::Fault::kFrozenTimestamp, loop::Fault::kTimeNotIncreasing, loop::Fault::kZeroDepth,
                                loop::Fault::kDepthOutOfRange, loop::Fault::kSkeletonMissing, loop::Fault::kSkeletonInvalid,
                                loop::Fault::kRecordFailed,  loop::Fault::kEventLost,       loop::Fault::kTimeJump};

struct Totals {
  Counts expected{}, counted{};
  std::uint64_t frames = 0, cycles = 0, steps_checked = 0, unnormalised = 0, seq_gaps = 0, segments = 0;
  long long allocations = 0;
  std::vector<std::uint64_t> overruns_by_frame;  // overruns of each segment, at the stream frame it ended
  std::vector<std::uint64_t> segment_end;
  long rss_first_minute = -1;
};

// Whether every event's seq is one more than the one before, from 0.
std::uint64_t seq_gaps(const std::string& text) {
  std::uint64_t gaps = 0;
  long long expected = 0;
  for (std::size_t at = text.find("\"seq\":"); at != std::string::npos; at = text.find("\"seq\":", at + 6)) {
    const long long seq = std::atoll(text.c_str() + at + 6);
    gaps += seq != expected;
    expected = seq + 1;
  }
  return gaps;
}

// Runs the loop to the end of its stream; checks the task belief after every cycle.
void run(loop::Runtime& rt, hal::MemoryEventSink& sink, Totals& t, std::uint64_t frame_budget) {
  rt.start();
  std::uint64_t last_slices = 0;
  while (rt.cycle()) {
    if (rt.frames() >= frame_budget) break;
    if (const dbn::TaskRecognizer* r = rt.recognizer(); r && rt.dbn().slices != last_slices) {
      last_slices = rt.dbn().slices;
      double sum = 0;
      bool finite = true;
      for (double p : r->filter().task_belief()) {
        finite = finite && std::isfinite(p) && p >= 0;
        sum += p;
      }
      ++t.steps_checked;
      t.unnormalised += !finite || std::fabs(sum - 1.0) > 1e-6;
    }
  }
  rt.finish(0.0);
  for (std::size_t k = 0; k < kFaults; ++k) t.counted[k] += rt.fault_count(static_cast<loop::Fault>(k));
  t.frames += rt.frames();
  t.cycles += rt.cycles();
  t.allocations += std::max(0LL, rt.allocations_after_start());
  if (rt.allocations_after_start() < 0) t.allocations = -1000000;  // not counted: a failure, not a pass
  t.seq_gaps += seq_gaps(sink.text());
  t.overruns_by_frame.push_back(rt.overruns_total());
  t.segment_end.push_back(t.frames);
  ++t.segments;
  sink.clear();
}

void row(bool& all, const char* name, bool pass, const std::string& figures) {
  std::printf("%-44s %-4s  %s\n", name, pass ? "PASS" : "FAIL", figures.c_str());
  all = all && pass;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t frames = 108000;
  std::string config_path = std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--frames" && k + 1 < argc) {
      unsigned long long v = 0;
      if (!tools::parse_count(argv[++k], 900, 10000000, v)) {
        std::cerr << "taskrec-soak: --frames `" << argv[k] << "`: a whole number in [900, 10000000]\n";
        return tools::kExitBadInput;
      }
      frames = v;
    } else if (a == "--config" && k + 1 < argc) {
      config_path = argv[++k];
    } else {
      std::cerr << "usage: taskrec-soak [--frames N (900..10^7, default 108000)] [--config FILE]\n";
      return a == "--help" || a == "-h" ? 0 : tools::kExitBadInput;
    }
  }
  io::RuntimeConfig config;
  io::ModelConfig model;
  std::string error;
  if (!io::load_runtime_config(config_path, config, error) || !io::load_model_config(config.model, model, error)) {
    std::cerr << "taskrec-soak: " << error << "\n";
    return tools::kExitBadInput;
  }
  const char* names[] = {"prepare_tea_1", "prepare_tea_2", "prepare_food", "prepare_coffee_milk"};
  std::vector<hal::sim::Scenario> scenarios(4);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::string path = std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + names[k] + ".yaml";
    if (!io::load_scenario(path, scenarios[k], error)) {
      std::cerr << "taskrec-soak: " << error << "\n";
      return tools::kExitBadInput;
    }
    inject(scenarios[k]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  hal::MemoryEventSink sink(16 << 20);
  hal::MonotonicPerfCounter perf;
  Totals t;
  const std::uint64_t minute = static_cast<std::uint64_t>(60000000 / config.frame_period_us);
  // Part 1: the simulated kitchen, the scenarios in turn, until the frame budget.
  for (std::size_t k = 0; t.frames < frames; k = (k + 1) % 4) {
    hal::VirtualClock clock;
    hal::SimKitchen sim(scenarios[k], config.kinect, clock, config.frame_period_us, io::sim_layout(config));
    if (sim.open() != hal::HalStatus::kOk) {
      std::cerr << "taskrec-soak: " << sim.last_error() << "\n";
      return tools::kExitBadInput;
    }
    loop::HalSet set{&sim, &sim, &sim, &clock, &perf, &sink, nullptr};
    loop::Runtime rt;
    loop::RuntimeOptions ro;
    ro.allocation_count = allocation_count;
    if (!rt.init(config, &model, set, ro, error)) {
      std::cerr << "taskrec-soak: " << error << "\n";
      return tools::kExitBadInput;
    }
    run(rt, sink, t, frames - t.frames);
    // The faults its cycles reached (a run cut short by the frame budget reaches fewer).
    for (std::size_t q = 0; q < scenarios[k].faults; ++q) {
      const hal::sim::InjectedFault& x = scenarios[k].fault[q];
      if (x.frame + x.frames < rt.cycles()) add_expected(x, t.expected);
    }
    if (t.rss_first_minute < 0 && t.frames >= minute) t.rss_first_minute = peak_rss_kib();
  }
  const double sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The leak check compares the stream with itself: its peak now against its peak after the first minute.
  // Part 2 below is another workload (a recorder's and a replay's buffers, the replay's per-frame tables),
  // whose peak is reported beside it.
  const long rss_stream_end = peak_rss_kib();
  // Part 2: the first scenario recorded live, one depth file truncated, replayed: the live faults again
  // (faults.txt) and one corrupt_file.
  const fs::path dir = fs::temp_directory_path() / ("taskrec_soak_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Totals live_rec, replayed;
  {
    hal::VirtualClock clock;
    hal::SimKitchen sim(scenarios[0], config.kinect, clock, config.frame_period_us, io::sim_layout(config));
    sim.open();
    hal::RecordingWriter recorder;
    hal::RecordingInfo info;
    for (std::size_t k = 0; k < sim.object_count(); ++k) info.objects.push_back(sim.object_name(k));
    if (!recorder.open(dir.string(), info, error)) {
      std::cerr << "taskrec-soak: " << error << "\n";
      return 1;
    }
    loop::HalSet set{&sim, &sim, &sim, &clock, &perf, &sink, &recorder};
    loop::Runtime rt;
    loop::RuntimeOptions ro;
    ro.allocation_count = allocation_count;
    if (!rt.init(config, &model, set, ro, error)) return 1;
    run(rt, sink, live_rec, ~0ULL);
    recorder.close();
  }
  std::vector<std::string> depth;
  {
    std::ifstream index_file(dir / "INDEX.txt");
    for (std::string line; std::getline(index_file, line);)
      if (line.rfind("d-", 0) == 0) depth.push_back(line);
  }
  if (depth.size() > 100) fs::resize_file(dir / depth[100], 1000);  // frame 102: between injected faults
  {
    hal::VirtualClock clock;
    hal::ReplayRecording replay(dir.string(), config.kinect, &clock, config.time_jump_us);
    if (replay.open() != hal::HalStatus::kOk) {
      std::cerr << "taskrec-soak: " << replay.last_error() << "\n";
      return 1;
    }
    loop::HalSet set{&replay, &replay, &replay, &clock, &perf, &sink, nullptr};
    loop::Runtime rt;
    loop::RuntimeOptions ro;
    ro.allocation_count = allocation_count;
    ro.hal_name = "replay";
    if (!rt.init(config, &model, set, ro, error)) return 1;
    run(rt, sink, replayed, ~0ULL);
  }
  fs::remove_all(dir);
  const long rss_end = peak_rss_kib();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("taskrec-soak: %llu frames (%.1f min of stream) in %llu cycles, %llu scenario runs, %.1f s "
              "(%.0f cycles/s); then a recorded, truncated, replayed run (%.1f s)\n",
              static_cast<unsigned long long>(t.frames), static_cast<double>(t.frames) / static_cast<double>(minute),
              static_cast<unsigned long long>(t.cycles), static_cast<unsigned long long>(t.segments), sim_seconds,
              static_cast<double>(t.cycles) / sim_seconds, seconds - sim_seconds);
  bool all = true;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%ld KiB at the end of the stream, %ld KiB after its first minute (bound +1024); %ld KiB after the "
                "recorded and replayed run",
                rss_stream_end, t.rss_first_minute, rss_end);
  row(all, "peak RSS end <= first minute + 1 MiB", rss_stream_end >= 0 && rss_stream_end <= t.rss_first_minute + 1024,
      buf);
  std::snprintf(buf, sizeof buf, "%lld in the cycles of %llu runs (+ %lld recorded, %lld replayed)", t.allocations,
                static_cast<unsigned long long>(t.segments), live_rec.allocations, replayed.allocations);
  row(all, "0 allocations after start", t.allocations == 0 && live_rec.allocations == 0 && replayed.allocations == 0, buf);
  std::string figures;
  bool exact = true;
  for (loop::Fault f : kChecked) {
    const std::size_t i = index(f);
    exact = exact && t.expected[i] == t.counted[i];
    if (t.expected[i] || t.counted[i])
      figures += std::string(loop::kFaultNames[i]) + " " + std::to_string(t.expected[i]) + "/" + std::to_string(t.counted[i]) + " ";
  }
  row(all, "every injected fault counted (injected/counted)", exact, figures);
  figures.clear();
  bool replay_exact = true;
  for (loop::Fault f : kChecked) {
    const std::size_t i = index(f);
    const std::uint64_t want = live_rec.counted[i] + (f == loop::Fault::kCorruptFile ? 1 : 0);
    replay_exact = replay_exact && replayed.counted[i] == want;
    if (want || replayed.counted[i])
      figures += std::string(loop::kFaultNames[i]) + " " + std::to_string(want) + "/" + std::to_string(replayed.counted[i]) + " ";
  }
  row(all, "replay of a truncated recording: live + 1 corrupt", replay_exact && depth.size() > 100, figures);
  std::snprintf(buf, sizeof buf, "%llu gaps in %llu runs", static_cast<unsigned long long>(t.seq_gaps + live_rec.seq_gaps + replayed.seq_gaps),
                static_cast<unsigned long long>(t.segments + 2));
  row(all, "seq without a gap", t.seq_gaps + live_rec.seq_gaps + replayed.seq_gaps == 0, buf);
  // Overruns in the first and the last window of stream (ten minutes, or a sixth of a shorter run), by the
  // runs that ended in it.
  const std::uint64_t window = std::min<std::uint64_t>(10 * minute, t.frames / 6);
  std::uint64_t first = 0, last = 0, first_runs = 0, last_runs = 0;
  for (std::size_t k = 0; k < t.segment_end.size(); ++k) {
    const std::uint64_t start = k ? t.segment_end[k - 1] : 0;
    if (start < window) first += t.overruns_by_frame[k], ++first_runs;
    if (t.segment_end[k] > t.frames - window) last += t.overruns_by_frame[k], ++last_runs;
  }
  // Per run, so that windows of different run counts compare; growing = last above twice first plus 1 % of
  // a run's cycles (the machine is shared: single overruns come and go with its load).
  const double fr = first_runs ? static_cast<double>(first) / static_cast<double>(first_runs) : 0;
  const double lr = last_runs ? static_cast<double>(last) / static_cast<double>(last_runs) : 0;
  const double run_cycles = static_cast<double>(t.cycles) / static_cast<double>(t.segments);
  std::snprintf(buf, sizeof buf, "first %llu frames: %.1f per run (%llu runs); last: %.1f per run (%llu runs)",
                static_cast<unsigned long long>(window), fr, static_cast<unsigned long long>(first_runs), lr,
                static_cast<unsigned long long>(last_runs));
  row(all, "overruns not growing (first vs last window)", lr <= 2 * fr + 0.01 * run_cycles, buf);
  std::snprintf(buf, sizeof buf, "%llu DBN steps checked, %llu not finite or not summing to 1 within 1e-6",
                static_cast<unsigned long long>(t.steps_checked + live_rec.steps_checked + replayed.steps_checked),
                static_cast<unsigned long long>(t.unnormalised + live_rec.unnormalised + replayed.unnormalised));
  row(all, "DBN belief normalised at every step",
      t.unnormalised + live_rec.unnormalised + replayed.unnormalised == 0 && t.steps_checked > 0, buf);
  std::printf("taskrec-soak: %s\n", all ? "PASS" : "FAIL");
  return all ? 0 : 1;
}

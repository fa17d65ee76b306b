#include "firmware_like/app/taskrec_app.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>

#include "firmware_like/app/config_search.hpp"
#include "firmware_like/app/live_view.hpp"
#include "firmware_like/app/realtime.hpp"
#include "firmware_like/app/run_plots.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/app/summary.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/loop/runtime.hpp"
#include "firmware_like/score/loop_scoring.hpp"
#include "algo/capacity.hpp"
#include "hal/common/clocks.hpp"
#include "hal/common/datagram_sink.hpp"
#include "hal/common/event_sinks.hpp"
#include "hal/common/systemd_notifier.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/freenect/freenect_camera.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/replay/replay_recording.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

namespace taskrec::app {

const char* usage() {
  return "usage: taskrec [--hal sim|kinect|replay] [--config FILE] [--scenario FILE] [--replay DIR]\n"
         "               [--record DIR] [--frames N] [--fast] [--events FILE|-|udp://H:P|unix:PATH]\n"
         "               [--events-remote] [--out DIR] [--view]\n"
         "               [--snapshot DIR] [--snapshot-every N] [--device N] [--realtime] [--progress]\n"
         "               [--quiet] [--budget-report] [--help]\n"
         "  --hal sim       the simulated kitchen (default), playing --scenario (default: the config's)\n"
         "  --hal kinect    a Kinect v1 through libfreenect (freenect.device_index in the config)\n"
         "  --hal replay    a recording in fakenect's format (--replay DIR; implied by --replay)\n"
         "  --config FILE   the runtime configuration; without it $TASKREC_CONFIG, /etc/taskrec/runtime.yaml,\n"
         "                  PREFIX/share/taskrec/runtime.yaml, then config/runtime.yaml of the source tree\n"
         "  --record DIR    also record the session (fakenect format + skeleton.txt + truth.txt)\n"
         "  --overwrite     let --record replace a recording already in DIR\n"
         "  --frames N      stop after N cycles\n"
         "  --fast          simulation and replay as fast as the machine allows (virtual time either way)\n"
         "  --events FILE   write the JSON-lines events to FILE (`-`: stdout; the summary then goes to stderr)\n"
         "  --events udp://127.0.0.1:PORT | unix:PATH  send each event line as one datagram, never blocking:\n"
         "                  what the receiver cannot take is dropped and counted (stats.events_dropped)\n"
         "  --events-remote allow a udp:// destination that is not on this machine\n"
         "  --out DIR       write the events to DIR/events.jsonl (unless --events) and their plots to DIR/plots\n"
         "  --view          a live window: colour, depth, clusters, tracked object, skeleton, task bars\n"
         "  --snapshot DIR  the same picture as DIR/view_FRAME.png every --snapshot-every frames (default 30)\n"
         "  --device N      --hal kinect: libfreenect's device index N (default: freenect.device_index)\n"
         "  --realtime      lock memory, prefault the stack, SCHED_FIFO, optional CPU (the config's `realtime:`)\n"
         "  --progress      frames, faults and recorded frames on stderr once a second of stream\n"
         "  --quiet         no summary\n"
         "  --budget-report the summary also gives each stage's p99 as a share of the frame period, and the\n"
         "                  cycle without the camera's grab (with the simulator: without its rendering)\n"
         "Ctrl-C or SIGTERM ends the run cleanly: the recording is closed and the summary printed. SIGHUP is\n"
         "refused (the configuration is read once, at start-up): restart the run to apply a change.\n"
         "With no arguments: the default simulated scenario, in real time, with a summary.\n"
         "The task DBN is fed the recognised gestures and objects (perception `real`). A configuration without\n"
         "gesture models or without a skeleton feeds it the simulator's true (action, object) at each subtask\n"
         "instead: ORACLE perception, labelled so in every event and in the summary.\n";
}

namespace {

volatile std::sig_atomic_t g_interrupted = 0, g_hangup = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }
extern "C" void on_hangup(int) { g_hangup = 1; }

bool parse(const std::vector<std::string>& args, AppOptions& o, std::ostream& err, bool& help) {
  help = false;
  bool hal_given = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    const auto value = [&](std::string& out) {
      if (k + 1 >= args.size()) {
        err << "taskrec: " << a << " needs a value\n" << usage();
        return false;
      }
      out = args[++k];
      return true;
    };
    // A decimal count in [lo, hi]; otherwise "taskrec: OPTION VALUE: expected WHAT".
    const auto count = [&](unsigned long long lo, unsigned long long hi, const char* what, unsigned long long& n) {
      std::string v;
      if (!value(v)) return false;
      char* end = nullptr;
      n = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-' || n < lo || n > hi) {
        err << "taskrec: " << a << " " << v << ": expected " << what << "\n";
        return false;
      }
      return true;
    };
    if (a == "--help" || a == "-h") {
      help = true;
    } else if (a == "--hal") {
      if (!value(o.hal)) return false;
      hal_given = true;
      if (o.hal != "sim" && o.hal != "kinect" && o.hal != "replay") {
        err << "taskrec: --hal " << o.hal << ": expected sim, kinect or replay\n";
        return false;
      }
    } else if (a == "--config") {
      if (!value(o.config)) return false;
    } else if (a == "--scenario") {
      if (!value(o.scenario)) return false;
    } else if (a == "--replay") {
      if (!value(o.replay)) return false;
    } else if (a == "--record") {
      if (!value(o.record)) return false;
    } else if (a == "--events") {
      if (!value(o.events)) return false;
    } else if (a == "--events-remote") {
      o.events_remote = true;
    } else if (a == "--frames") {
      if (!count(0, ~0ull, "a number of cycles", o.frames)) return false;
    } else if (a == "--out") {
      if (!value(o.out)) return false;
    } else if (a == "--snapshot") {
      if (!value(o.snapshot)) return false;
    } else if (a == "--snapshot-every") {
      unsigned long long n = 0;
      if (!count(1, 100000, "a number of frames in [1, 100000]", n)) return false;
      o.snapshot_every = static_cast<std::uint32_t>(n);
    } else if (a == "--device") {
      unsigned long long n = 0;
      if (!count(0, 15, "libfreenect's device index in [0, 15]", n)) return false;
      o.device = static_cast<int>(n);
    } else if (a == "--overwrite") {
      o.overwrite = true;
    } else if (a == "--progress") {
      o.progress = true;
    } else if (a == "--view") {
      o.view = true;
    } else if (a == "--fast") {
      o.fast = true;
    } else if (a == "--realtime") {
      o.realtime = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--budget-report") {
      o.budget_report = true;
    } else {
      err << "taskrec: unknown option `" << a << "`\n" << usage();
      return false;
    }
  }
  if (!o.replay.empty() && !hal_given) o.hal = "replay";
  if (o.hal == "replay" && o.replay.empty()) {
    err << "taskrec: --hal replay needs --replay DIR\n";
    return false;
  }
  if (o.hal != "replay" && !o.replay.empty()) {
    err << "taskrec: --replay is for --hal replay\n";
    return false;
  }
  if (o.device >= 0 && o.hal != "kinect") {
    err << "taskrec: --device is for --hal kinect\n";
    return false;
  }
  if (o.hal != "sim" && !o.scenario.empty()) {
    err << "taskrec: --scenario is for --hal sim\n";
    return false;
  }
  return true;
}

}  // namespace

int run_taskrec(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                std::size_t (*allocation_count)()) {
  AppOptions o;
  bool help = false;
  if (!parse(args, o, err, help)) return 2;
  if (help) {
    out << usage();
    return 0;
  }
  const ConfigChoice chosen =
      find_runtime_config(o.config, std::getenv("TASKREC_CONFIG"), executable_path(), TASKREC_SOURCE_DIR, is_regular_file);
  o.config = chosen.path;
  io::RuntimeConfig config;
  std::string error;
  if (!io::load_runtime_config(o.config, config, error)) {
    err << "taskrec: " << error << " (the configuration from " << chosen.source << ")\n";
    return 2;
  }
  auto model = std::make_unique<io::ModelConfig>();
  if (!io::load_model_config(config.model, *model, error)) {
    err << "taskrec: " << error << "\n";
    return 2;
  }

  // The HAL, chosen here and only here.
  std::unique_ptr<hal::Clock> clock;
  if (o.hal == "kinect") clock = std::make_unique<hal::MonotonicClock>();
  else if (o.fast) clock = std::make_unique<hal::VirtualClock>();
  else clock = std::make_unique<hal::PacedVirtualClock>();
  hal::MonotonicPerfCounter perf;
  hal::sim::Scenario scenario;
  std::unique_ptr<hal::SimKitchen> sim, person_sim;
  std::unique_ptr<hal::ReplayRecording> replay;
  std::unique_ptr<hal::FreenectCamera> kinect, person_kinect;
  loop::HalSet set;
  std::string source;
  if (o.hal == "sim") {
    const std::string path = o.scenario.empty() ? config.scenario : o.scenario;
    if (!io::load_scenario(path, scenario, error) ||
        !io::check_scenario_task(scenario, model->model.task_names, path, config.model, error)) {
      err << "taskrec: " << error << "\n";
      return 2;
    }
    sim = std::make_unique<hal::SimKitchen>(scenario, config.kinect, *clock, config.frame_period_us, io::sim_layout(config));
    if (sim->open() != hal::HalStatus::kOk) {
      err << "taskrec: " << sim->last_error() << "\n";
      return 2;
    }
    set.camera = sim.get();
    set.skeleton = sim.get();
    set.truth = sim.get();
    if (config.person_camera.present) {
      // The paper's second Kinect: the same scene rendered from the person camera's pose; the skeleton
      // comes from it, in its frame, and the loop brings it into the table camera's frame.
      hal::sim::KitchenLayout person = io::sim_layout(config);
      person.camera = config.person_camera.position;
      person.camera_yaw_rad = config.person_camera.yaw_rad;
      person.camera_pitch_rad = config.person_camera.pitch_rad;
      person_sim = std::make_unique<hal::SimKitchen>(scenario, config.kinect, *clock, config.frame_period_us, person);
      if (person_sim->open() != hal::HalStatus::kOk) {
        err << "taskrec: person camera: " << person_sim->last_error() << "\n";
        return 2;
      }
      set.person_camera = person_sim.get();
      set.skeleton = person_sim.get();
    }
    source = "scenario " + scenario.name + " (" + path + ")";
  } else if (o.hal == "replay") {
    replay = std::make_unique<hal::ReplayRecording>(o.replay, config.kinect, clock.get(), config.time_jump_us);
    if (replay->open() != hal::HalStatus::kOk) {
      err << "taskrec: " << replay->last_error() << "\n";
      return 2;
    }
    set.camera = replay.get();
    if (replay->has_skeleton()) set.skeleton = replay.get();
    if (replay->has_truth()) set.truth = replay.get();
    source = "recording " + o.replay + " (" + std::to_string(replay->frames()) + " frames, " + replay->source() + ")";
  } else {
    hal::FreenectSettings fs;
    fs.device_index = o.device >= 0 ? o.device : config.device_index;
    fs.reconnect_every = config.reconnect_every;
    fs.timeout_us = config.watchdog_us;
    kinect = std::make_unique<hal::FreenectCamera>(config.kinect, fs, *clock);
    // A Kinect v1 gives no skeleton: it is found in the depth (of the person camera when there are two).
    if (config.person_camera.present) {
      hal::FreenectSettings ps = fs;
      ps.device_index = config.person_camera.device_index;
      person_kinect = std::make_unique<hal::FreenectCamera>(config.kinect, ps, *clock);
    }
    hal::RgbdCamera* table = kinect.get();
    hal::RgbdCamera* person_cam = person_kinect.get();
    for (hal::RgbdCamera* cam : {table, person_cam}) {
      if (cam && cam->open() != hal::HalStatus::kOk) {
        // Not fatal: the loop runs, counts the lost device and tries to reconnect.
        err << "taskrec: " << cam->last_error() << " (the loop goes on and retries)\n";
      }
    }
    set.camera = table;
    set.person_camera = person_cam;
    // The loop's depth_skeleton stage finds the joints in the depth.
    set.skeleton_from_depth = config.background_frames > 0;
    source = "Kinect " + std::to_string(fs.device_index);
    if (person_kinect) source += " and person Kinect " + std::to_string(config.person_camera.device_index);
    if (set.skeleton_from_depth) source += ", skeleton from depth (the first " + std::to_string(config.background_frames) +
                        " frames learn the empty scene)";
  }
  hal::RecordingWriter recorder;
  if (!o.record.empty()) {
    hal::RecordingInfo info;
    info.source = o.hal == "kinect" ? "kinect" : (o.hal == "replay" ? replay->source() : "sim");
    info.disparity_registered = o.hal == "sim" || (replay && replay->disparity_registered());
    info.frame_period_us = config.frame_period_us;
    info.overwrite = o.overwrite;
    if (set.truth) {
      for (std::size_t k = 0; k < set.truth->object_count(); ++k) info.objects.push_back(set.truth->object_name(k));
    }
    if (o.hal == "sim") {
      // A simulated recording comes labelled from the truth (docs/hal.md): its gesture segments and task, and
      // a view of every object in sight twice a second.
      info.task = scenario.expected_task;
      info.view_every = 15;
    }
    if (!recorder.open(o.record, info, error)) {
      err << "taskrec: " << error << "\n";
      return recorder.refused_existing() ? 2 : 1;  // refused without --overwrite; or it cannot be written
    }
    set.recorder = &recorder;
  }
  hal::FdEventSink file_sink;
  struct NullSink final : hal::EventSink {
    bool write_line(std::string_view) override { return true; }
    bool flush() override { return true; }
  } null_sink;
  if (!o.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) {
      err << "taskrec: --out " << o.out << ": cannot create the folder: " << ec.message() << "\n";
      return 1;
    }
    if (o.events.empty()) o.events = (std::filesystem::path(o.out) / "events.jsonl").string();
  }
  hal::DatagramEventSink datagram_sink;
  const bool datagrams = hal::is_datagram_uri(o.events);
  if (datagrams && !o.out.empty()) {
    err << "taskrec: --out writes the events to a file for its plots; it does not go with --events " << o.events
        << "\n";
    return 2;
  }
  if (datagrams) {
    // The longest line the loop writes is its event buffer's capacity: refused now if it cannot be one datagram.
    if (!datagram_sink.open(o.events, o.events_remote, capacity::kMaxEventBytes, error)) {
      err << "taskrec: --events: " << error << "\n";
      return 2;
    }
    set.sink = &datagram_sink;
  } else if (!o.events.empty()) {
    if (!file_sink.open(o.events, error)) {
      err << "taskrec: " << error << "\n";
      return 1;  // an output that cannot be written
    }
    set.sink = &file_sink;
  } else {
    set.sink = &null_sink;
  }
  set.clock = clock.get();
  set.perf = &perf;
  hal::SystemdNotifier notifier;  // does nothing unless systemd started us (NOTIFY_SOCKET)
  set.notifier = &notifier;

  LiveView view;
  if ((o.view || !o.snapshot.empty()) && !view.open(o.view, o.snapshot, o.snapshot_every, error)) {
    err << "taskrec: " << error << "\n";
    return 2;
  }
  loop::Runtime runtime;
  loop::RuntimeOptions ro;
  ro.max_cycles = o.frames;
  ro.allocation_count = allocation_count;
  ro.hal_name = o.hal;
  if (!runtime.init(config, model.get(), set, ro, error)) {
    err << "taskrec: " << error << "\n";
    return 2;
  }
  // The observations scored against the truth outside the loop, between its cycles.
  score::LoopScoring scoring;
  scoring.init(runtime, set.truth);
  // The real-time mode, after every buffer is allocated (so MCL_CURRENT locks them) and before the loop.
  std::string realtime_applied;
  if (o.realtime || config.realtime.enabled) {
    const RealtimeResult rt = apply_realtime(config.realtime);
    err << rt.report;
    if (!rt.ok && config.realtime.required) {
      err << "taskrec: realtime: " << o.config << " sets `realtime.required`: not starting without it\n";
      return 2;
    }
    realtime_applied = rt.applied;
  }
  const auto t0 = std::chrono::steady_clock::now();
  runtime.start();
  g_interrupted = 0;
  g_hangup = 0;
  const auto previous_int = std::signal(SIGINT, on_interrupt);
  const auto previous_term = std::signal(SIGTERM, on_interrupt);
  const auto previous_hup = std::signal(SIGHUP, on_hangup);
  bool more = true;
  std::uint64_t progress_at = 0;
  while (more && !g_interrupted) {
    more = runtime.cycle();
    scoring.after_cycle(runtime);
    if (g_hangup) {
      g_hangup = 0;
      err << "taskrec: SIGHUP ignored: the configuration (" << o.config
          << ") is read once, at start-up; restart the run to apply a change\n";
    }
    if (o.progress && runtime.cycles() >= progress_at) {
      progress_at = runtime.cycles() + static_cast<std::uint64_t>(1000000 / config.frame_period_us);
      err << "\r" << o.hal << ": " << runtime.frames() << " frames in " << runtime.cycles() << " cycles, "
          << runtime.faults_total() << " faults" << (set.recorder ? ", recording to " + o.record : std::string())
          << "   " << std::flush;
    }
    if (!view.update(runtime, error)) {
      err << "taskrec: " << error << "\n";
      return 1;
    }
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  std::signal(SIGHUP, previous_hup);
  if (o.progress) err << "\n";
  if (g_interrupted) err << "taskrec: interrupted after " << runtime.cycles() << " cycles\n";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  runtime.finish(wall);
  scoring.after_finish(runtime);
  const bool record_closed = recorder.close();
  std::ostream& report = o.events == "-" ? err : out;
  if (!o.quiet) {
    summary(report, o, source, runtime, scoring, config.frame_period_us, wall);
    report << "  config " << o.config << " (" << chosen.source << ")\n";
    if (!realtime_applied.empty()) report << "  realtime: " << realtime_applied << "\n";
    report_wake_lateness(report, *clock);
  }
  if (view.written() > 0 && !o.quiet) {
    report << "  view: " << view.written() << " snapshots in " << o.snapshot << " (last " << view.last_path() << ")\n";
  }
  if (!o.out.empty() && o.events != "-") {
    file_sink.flush();
    std::string plot_error;
    std::vector<std::string> plots;
    if (!write_plots(o.events, (std::filesystem::path(o.out) / "plots").string(), plots, plot_error)) {
      err << "taskrec: " << plot_error << "\n";
      return 1;
    }
    if (!o.quiet) {
      report << "  events " << o.events << "\n  plots";
      for (const auto& p : plots) report << " " << p;
      report << "\n";
    }
  }
  if (!record_closed) {
    err << "taskrec: --record " << o.record << ": " << recorder.last_error() << "\n";
    return 1;
  }
  if (const std::uint64_t lost = runtime.fault_count(loop::Fault::kRecordFailed); lost > 0) {
    err << "taskrec: --record " << o.record << ": " << lost << " writes failed (" << runtime.frames()
        << " frames grabbed), the recording is incomplete; the last error: " << recorder.last_error() << "\n";
    return 1;
  }
  if (runtime.fault_count(loop::Fault::kEventLost) > 0 && !o.events.empty()) {
    err << "taskrec: " << runtime.fault_count(loop::Fault::kEventLost) << " events could not be written to "
        << o.events << "\n";
    return 1;
  }
  return 0;
}

}  // namespace taskrec::app

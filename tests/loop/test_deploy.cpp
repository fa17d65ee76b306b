// The runtime as a service: the systemd notifications from the loop's own cycles (READY after start-up,
// WATCHDOG while it cycles, none while a stage hangs, STOPPING at the end) against a local NOTIFY_SOCKET,
// and a scenario's events over UDP and a Unix socket, the same lines as the file sink.
#include <doctest/doctest.h>

#include <unistd.h>


#include <atomic>
#include <chrono>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "firmware_like/app/taskrec_app.hpp"
#include "hal/common/systemd_notifier.hpp"
#include "tests/hal/socket_support.hpp"
#include "tests/loop/loop_support.hpp"
#include "tests/temp_path.hpp"
#include "tools/listen/listener.hpp"

using namespace taskrec;
using namespace std::chrono_literals;

namespace {

// The fault-injection hook: a camera whose grab() stalls while `hang` is set, as a device that stops
// delivering inside its driver call would.
class HangingCamera final : public hal::RgbdCamera {
 public:
  explicit HangingCamera(hal::RgbdCamera& inner) : inner_(inner) {}
  hal::HalStatus open() override { return inner_.open(); }
  hal::HalStatus grab(hal::RgbdFrame& frame) override {
    while (hang.load()) std::this_thread::sleep_for(1ms);
    return inner_.grab(frame);
  }
  void close() override { inner_.close(); }
  const char* last_error() const override { return inner_.last_error(); }
  const char* name() const override { return "hanging camera"; }
  std::atomic<bool> hang{false};

 private:
  hal::RgbdCamera& inner_;
};

std::string strip_stats_timings(const std::string& events) {
  // Every line but the last (stats, with the machine's timings).
  const auto ls = testing::lines(events);
  std::string out;
  for (std::size_t k = 0; k + 1 < ls.size(); ++k) out += ls[k] + "\n";
  return out;
}


}  // namespace

TEST_CASE("service watchdog: READY after start-up, WATCHDOG while the loop cycles, none while a stage hangs") {
  testing::NotifySocket notify("watchdog.sock");
  ::setenv("NOTIFY_SOCKET", notify.path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "400000", 1);  // kicked every 3 cycles of 33.3 ms
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  const auto config = testing::oracle_config();
  const auto scenario = testing::short_scenario();
  hal::PacedVirtualClock clock;  // real time, as on the robot
  hal::MonotonicPerfCounter perf;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  HangingCamera camera(sim);
  hal::MemoryEventSink sink(4 << 20);
  hal::SystemdNotifier notifier;
  loop::HalSet set{&camera, &sim, &sim, &clock, &perf, &sink, nullptr};
  set.notifier = &notifier;
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.max_cycles = 75;  // 2.5 s of stream
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, &testing::kitchen_model(), set, ro, error), error);
  std::thread loop_thread([&] {
    rt.start();
    rt.run();
    rt.finish(0.0);
  });
  CHECK(notify.next(2000) == "READY=1");
  CHECK(notify.count("WATCHDOG=1", 400) >= 2);  // about 4 in 0.4 s
  camera.hang = true;
  notify.count("WATCHDOG=1", 150);  // a kick already on its way
  const int while_hung = notify.count("WATCHDOG=1", 600);
  camera.hang = false;
  CHECK(while_hung == 0);
  CHECK(notify.count("WATCHDOG=1", 400) >= 2);
  loop_thread.join();
  std::string last;
  for (std::string m = notify.next(500); !m.empty(); m = notify.next(200)) last = m;
  CHECK(last == "STOPPING=1");
  CHECK(notifier.failures() == 0);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

TEST_CASE("events over UDP and a Unix socket: the same lines as the file sink, in order, and every drop counted") {
  const std::string scenario = std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/prepare_tea_2.yaml";
  const auto file = testing::temp_path("deploy_events.jsonl").string();
  std::string out, err;
  // The first 240 cycles (8 s of stream: gestures, steps, a segmentation) keep the test short.
  const std::string frames = "240";
  REQUIRE(testing::run_app({"--fast", "--scenario", scenario, "--frames", frames, "--events", file, "--quiet"}, out, err) == 0);
  const std::string expected = strip_stats_timings(testing::read_text(file));
  std::remove(file.c_str());
  REQUIRE(!expected.empty());

  for (const std::string& uri : std::vector<std::string>{"unix:" + testing::temp_path("deploy.sock").string(),
                                "udp://127.0.0.1:" + std::to_string(testing::free_udp_port())}) {
    CAPTURE(uri);
    tools::EventListener listener;
    listener.open(uri, false);
    std::string received;
    std::thread reader([&] {
      // Until the stats event, the last of a run.
      while (const auto line = listener.receive(5000)) {
        listener.follow(*line);
        received += *line;
        if (line->find("\"type\":\"stats\"") != std::string::npos) break;
      }
    });
    const int rc = testing::run_app({"--fast", "--scenario", scenario, "--frames", frames, "--events", uri, "--quiet"}, out, err);
    reader.join();
    CHECK(rc == 0);
    if (uri.rfind("udp:", 0) == 0) {
      // The listener's receive buffer holds the whole run: nothing may be missing.
      CHECK(listener.lost() == 0);
      CHECK(strip_stats_timings(received) == expected);
      CHECK(received.find("\"events_dropped\":0,") != std::string::npos);
      continue;
    }
    // A Unix datagram socket queues at most net.unix.max_dgram_qlen datagrams (10 by default), so a run at
    // full speed outpaces a reader that is descheduled for a moment (a loaded machine, a sanitizer build),
    // and the sink then drops, as it must, rather than block the loop. What must hold: the lines that
    // arrive are the file's, in its order, and every missing one is counted, by the listener's sequence
    // gaps and exactly by the sender's events_dropped.
    const std::vector<std::string> want = testing::lines(expected);
    std::vector<std::string> got = testing::lines(received);
    const bool stats = !got.empty() && got.back().find("\"type\":\"stats\"") != std::string::npos;
    if (stats) got.pop_back();
    std::size_t at = 0;
    bool in_order = true;
    for (const std::string& line : got) {
      while (at < want.size() && want[at] != line) ++at;
      if (at == want.size()) in_order = false;
      else ++at;
    }
    CHECK(in_order);
    const std::size_t missing = want.size() - got.size();
    CHECK(got.size() * 2 >= want.size());
    CHECK(listener.lost() <= missing);
    if (stats) CHECK(received.find("\"events_dropped\":" + std::to_string(missing) + ",") != std::string::npos);
  }

  // Nobody listening: every line is dropped, counted, and the run is not slowed or stopped by it.
  const std::string nobody = "unix:" + testing::temp_path("nobody.sock").string();
  REQUIRE(testing::run_app({"--fast", "--scenario", scenario, "--frames", frames, "--events", nobody}, out, err) == 0);
  const std::size_t events = testing::lines(expected).size() + 1;
  CHECK(out.find(std::to_string(events) + " events (" + std::to_string(events) + " dropped") != std::string::npos);
}

TEST_CASE("events to another machine need --events-remote, and --out does not go with datagrams") {
  std::string out, err;
  CHECK(testing::run_app({"--fast", "--frames", "3", "--events", "udp://192.0.2.7:9000"}, out, err) == 2);
  CHECK(err.find("--events-remote") != std::string::npos);
  CHECK(testing::run_app({"--fast", "--frames", "3", "--events", "udp://127.0.0.1:0"}, out, err) == 2);
  CHECK(err.find("port must be a number in [1, 65535]") != std::string::npos);
  CHECK(testing::run_app({"--fast", "--frames", "3", "--events", "unix:/tmp/x.sock", "--out", "/tmp/x"}, out, err) == 2);
  CHECK(err.find("--out writes the events to a file") != std::string::npos);
}

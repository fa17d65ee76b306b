// The stream's faults across a recording and its replay: a time jump is one fault and the cycle clock
// follows it (replay, paced replay, a clock the loop fell behind), a live fault is reported by the replay
// with its live kind, and --record that cannot write a frame ends with status 1.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "tests/loop/loop_support.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

namespace {

std::size_t fault(const testing::LoopRun& r, loop::Fault f) { return r.faults[static_cast<std::size_t>(f)]; }

constexpr std::int64_t kPeriod = 33333;
constexpr std::int64_t kJumpUs = 1000000LL * 1000000;  // 11.6 days

// A recording written frame by frame with chosen times: `before` frames from `first_us`, then `after`
// frames from `second_us`, one period apart; a flat wall at 1 m so no other fault arises.
void write_jumping_recording(const std::string& dir, int before, int after, std::int64_t first_us,
                             std::int64_t second_us) {
  hal::FrameBuffers buffers;
  buffers.allocate();
  hal::RgbdFrame f = buffers.view();
  for (std::size_t k = 0; k < hal::kPixels; ++k) {
    f.depth_mm[k] = 1000;
    f.disparity[k] = 600;
  }
  f.disparity_registered = true;
  hal::RecordingWriter w;
  hal::RecordingInfo info;
  info.source = "kinect";
  std::string error;
  REQUIRE_MESSAGE(w.open(dir, info, error), error);
  for (int k = 0; k < before + after; ++k) {
    f.time_us = k < before ? first_us + k * kPeriod : second_us + (k - before) * kPeriod;
    f.device_timestamp = static_cast<std::uint32_t>(k * 1000 + 7);
    f.number = static_cast<std::uint64_t>(k);
    REQUIRE(w.write(f, nullptr, nullptr) == hal::HalStatus::kOk);
  }
  w.close();
}

// The loop on a replay of `dir` with `clock`; its faults and cycles.
testing::LoopRun replay_with(const std::string& dir, hal::Clock& clock) {
  const io::RuntimeConfig config = testing::oracle_config();
  hal::MonotonicPerfCounter perf;
  hal::ReplayRecording replay(dir, config.kinect, &clock, config.time_jump_us);
  REQUIRE_MESSAGE(replay.open() == hal::HalStatus::kOk, replay.last_error());
  hal::MemoryEventSink sink(1 << 20);
  loop::HalSet set{&replay, nullptr, nullptr, &clock, &perf, &sink, nullptr};
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  ro.hal_name = "replay";
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, nullptr, set, ro, error), error);
  rt.start();
  rt.run();
  rt.finish(0.0);
  testing::LoopRun out;
  testing::collect(rt, sink, out);
  return out;
}

}  // namespace

TEST_CASE("a replay whose time jumps 11.6 days ahead: one time_jump fault, the clock follows, no cycle paced through") {
  TempDir dir("jump");
  write_jumping_recording(dir.str(), 10, 10, 0, kJumpUs);
  hal::VirtualClock clock;
  const auto r = replay_with(dir.str(), clock);
  testing::check_seq(r.events);
  CHECK(r.frames == 20);
  CHECK(r.cycles == 21);  // one per frame, and the one that found the end
  CHECK(fault(r, loop::Fault::kTimeJump) == 1);
  CHECK(fault(r, loop::Fault::kFrameMissing) == 0);
  CHECK(fault(r, loop::Fault::kFrameGap) == 0);
  CHECK(fault(r, loop::Fault::kStalled) == 0);
  CHECK(fault(r, loop::Fault::kTimeNotIncreasing) == 0);
  CHECK(r.events.find("frame 10: its time 1000000000000 us is") != std::string::npos);
  // The frames after the jump come one per cycle at their recorded times.
  CHECK(clock.now_us() == kJumpUs + 10 * kPeriod);
}

TEST_CASE("a paced replay (real time) does not sleep through a time jump") {
  TempDir dir("jump_paced");
  write_jumping_recording(dir.str(), 3, 3, 0, kJumpUs);
  hal::PacedVirtualClock clock;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = replay_with(dir.str(), clock);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.frames == 6);
  CHECK(fault(r, loop::Fault::kTimeJump) == 1);
  CHECK(s < 5.0);  // 7 cycles of 33 ms: well under, and not 11.6 days
}

TEST_CASE("a jump backwards in a replay is one time_not_increasing fault, and the frames still come one a cycle") {
  TempDir dir("jump_back");
  write_jumping_recording(dir.str(), 10, 10, kJumpUs, 0);
  hal::VirtualClock clock;
  const auto r = replay_with(dir.str(), clock);
  CHECK(r.frames == 20);
  CHECK(r.cycles == 21);
  CHECK(fault(r, loop::Fault::kTimeNotIncreasing) == 1);
  CHECK(fault(r, loop::Fault::kTimeJump) == 0);
  CHECK(fault(r, loop::Fault::kFrameMissing) == 0);
}

namespace {

// A device whose frames carry the clock's time (as a Kinect's do), and a clock that leaps one hour ahead
// at the 6th wait, as when the process is stopped and continued.
class LeapingClock final : public hal::Clock {
 public:
  std::int64_t now_us() const override { return now_; }
  void wait_until(std::int64_t t) override {
    if (++waits_ == 6) now_ += 3600LL * 1000000;
    if (t > now_) now_ = t;
  }

 private:
  std::int64_t now_ = 0;
  int waits_ = 0;
};

class ClockCamera final : public hal::RgbdCamera {
 public:
  ClockCamera(const hal::Clock& clock, int frames) : clock_(clock), frames_(frames) {}
  hal::HalStatus open() override { return hal::HalStatus::kOk; }
  hal::HalStatus grab(hal::RgbdFrame& f) override {
    if (n_ >= static_cast<std::uint64_t>(frames_)) return hal::HalStatus::kEndOfStream;
    for (std::size_t k = 0; k < hal::kPixels; ++k) f.depth_mm[k] = 1000;
    f.time_us = clock_.now_us();
    f.device_timestamp = static_cast<std::uint32_t>(f.time_us);
    f.number = n_++;
    return hal::HalStatus::kOk;
  }
  void close() override {}
  const char* last_error() const override { return "end"; }
  const char* name() const override { return "clock camera"; }

 private:
  const hal::Clock& clock_;
  int frames_;
  std::uint64_t n_ = 0;
};

}  // namespace

TEST_CASE("a loop that fell an hour behind its clock: one time_jump fault, the missed cycles are not run") {
  const io::RuntimeConfig config = testing::oracle_config();
  LeapingClock clock;
  ClockCamera camera(clock, 12);
  hal::MonotonicPerfCounter perf;
  hal::MemoryEventSink sink(1 << 20);
  loop::HalSet set{&camera, nullptr, nullptr, &clock, &perf, &sink, nullptr};
  loop::Runtime rt;
  loop::RuntimeOptions ro;
  std::string error;
  REQUIRE_MESSAGE(rt.init(config, nullptr, set, ro, error), error);
  rt.start();
  rt.run();
  rt.finish(0.0);
  testing::LoopRun r;
  testing::collect(rt, sink, r);
  CHECK(r.frames == 12);
  CHECK(r.cycles == 13);
  CHECK(fault(r, loop::Fault::kTimeJump) == 1);
  CHECK(r.events.find("frame 5: its time 3600133332 us is 3599966667 us ahead of the cycle's slot") != std::string::npos);
  CHECK(fault(r, loop::Fault::kFrameGap) == 0);
}

TEST_CASE("record a faulted run, replay it: the replay reports each fault with its live kind and message") {
  const auto scenario = testing::short_scenario(
      "faults:\n"
      "  - frame: 30\n    kind: drop\n    frames: 2\n"
      "  - frame: 40\n    kind: freeze_timestamp\n"
      "  - frame: 50\n    kind: zero_depth\n"
      "  - frame: 70\n    kind: nan_skeleton\n"
      "  - frame: 80\n    kind: vanish\n    frames: 5\n");
  TempDir dir("faulted");
  const auto live = testing::run_sim(scenario, dir.str());
  const auto replay = testing::run_replay(dir.str());
  CHECK(fault(live, loop::Fault::kSkeletonInvalid) == 1);
  CHECK(fault(live, loop::Fault::kDeviceLost) == 5);
  CHECK(fault(live, loop::Fault::kFrameMissing) == 2);
  for (std::size_t k = 0; k < live.faults.size(); ++k) {
    CAPTURE(loop::kFaultNames[k]);
    CHECK(replay.faults[k] == live.faults[k]);
  }
  // Every fault event is the live one, kind, status and message; only the loop's own watchdog names the
  // camera it waits on (`sim`, then `replay`).
  const auto fault_lines = [](const std::string& events) {
    std::string out;
    for (auto l : testing::lines(events)) {
      if (l.find("\"type\":\"fault\"") == std::string::npos) continue;
      if (const auto at = l.find("\"message\":\"replay: no frame for"); at != std::string::npos) l.replace(at + 11, 6, "sim");
      out += l + "\n";
    }
    return out;
  };
  CHECK(fault_lines(replay.events) == fault_lines(live.events));
  CHECK(replay.events.find("\"fault\":\"device_lost\",\"status\":\"device_lost\",\"message\":\"sim: the device "
                           "vanished at frame 80") != std::string::npos);
  CHECK(replay.events.find("\"fault\":\"skeleton_invalid\",\"status\":\"corrupt\",\"message\":\"frame 70: joint "
                           "right_hand is not finite") != std::string::npos);
}

TEST_CASE("taskrec --record in the simulator writes the labels from the truth") {
  TempDir dir("record_labels");
  std::string out, err;
  REQUIRE(testing::run_app({"--fast", "--frames", "8", "--quiet", "--record", dir.str() + "/r"}, out, err) == 0);
  // The default scenario (prepare_tea_1) starts with its start gesture; the cup stands at pixel (190, 304).
  CHECK(testing::read_text(dir.str() + "/r/labels.txt").find("\ntask prepare_tea\n0 7 start -\n") != std::string::npos);
  CHECK(testing::read_text(dir.str() + "/r/objects.txt").find("\n0 190 304 cup\n") != std::string::npos);
}

TEST_CASE("taskrec --record that cannot write any frame exits 1 with one line naming the recording") {
  TempDir dir("record_fails");
  const std::string first = dir.str() + "/first", second = dir.str() + "/second";
  std::string out, err;
  REQUIRE(testing::run_app({"--fast", "--frames", "8", "--record", first, "--events", dir.str() + "/1.jsonl"}, out,
                           err) == 0);
  // The second recording's depth files are taken by folders of the same names: every frame's write fails.
  std::filesystem::create_directories(second);
  std::ifstream index(first + "/INDEX.txt");
  std::size_t taken = 0;
  for (std::string line; std::getline(index, line);) {
    if (line.rfind("d-", 0) == 0) taken += std::filesystem::create_directory(second + "/" + line);
  }
  REQUIRE(taken == 8);
  const int rc = testing::run_app({"--fast", "--frames", "8", "--quiet", "--record", second, "--events",
                                   dir.str() + "/2.jsonl"}, out, err);
  CHECK(rc == 1);
  INFO(err);
  CHECK(testing::count(err, "\n") == 1);
  CHECK(err.rfind("taskrec: --record " + second + ": 8 writes failed (8 frames grabbed)", 0) == 0);
}

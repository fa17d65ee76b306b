// The libfreenect backend for real, through Debian's fakenect: CTest puts fakenect's libfreenect.so first on
// LD_LIBRARY_PATH, so the backend's calls go to fakenect, which replays a recording (FAKENECT_PATH) through
// libfreenect's own API and buffer hooks. fakenect keeps its state in globals and never rewinds, so each
// case is one fakenect session (CTest runs every case in its own process).
#include <dlfcn.h>
#include <doctest/doctest.h>
#include <libfreenect.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "firmware_like/app/taskrec_app.hpp"
#include "hal/common/clocks.hpp"
#include "hal/freenect/freenect_camera.hpp"
#include "tests/hal/contract.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

namespace {

// true when this process runs against fakenect; false (with a message) when it was started by hand
// without it. Under CTest (TASKREC_EXPECT_FAKENECT=1) its absence is a failure.
bool fakenect_loaded() {
  Dl_info info{};
  const bool ok = dladdr(reinterpret_cast<void*>(&freenect_init), &info) != 0 && info.dli_fname &&
                  std::strstr(info.dli_fname, "fakenect") != nullptr;
  if (!ok) {
    const char* expect = std::getenv("TASKREC_EXPECT_FAKENECT");
    if (expect && std::string(expect) == "1") FAIL("libfreenect is not fakenect's: LD_LIBRARY_PATH is wrong");
    MESSAGE("skipped: run through ctest, which puts fakenect's libfreenect.so on LD_LIBRARY_PATH");
  }
  return ok;
}

// fakenect sleeps the recorded gaps between frames, and does not pace from a zero time: start at 1 s.
void record_frames(const std::string& dir, std::size_t frames) { testing::record_sim(dir, frames, false, 1000000); }

}  // namespace

TEST_CASE("HAL contract: the libfreenect backend through fakenect") {
  if (!fakenect_loaded()) return;
  TempDir dir("fakenect");
  record_frames(dir.str(), 10);
  ::setenv("FAKENECT_PATH", dir.str().c_str(), 1);
  const auto config = testing::default_config();
  hal::MonotonicClock clock;
  hal::FreenectCamera kinect(config.kinect, hal::FreenectSettings{}, clock);
  testing::ContractExpectations e;
  e.frames = 10;
  e.end = hal::HalStatus::kDeviceLost;  // the recording ends: to libfreenect's user, the device is gone
  testing::check_camera_contract(kinect, config.kinect, e, [](std::size_t) {});
}

TEST_CASE("the NYU frame through libfreenect's buffer hooks equals the replay backend's, then the device is lost") {
  if (!fakenect_loaded()) return;
  TempDir dir("fakenect-nyu");
  if (!testing::nyu_folder(dir)) {
    MESSAGE("skipped: the NYU frame is absent");
    return;
  }
  ::setenv("FAKENECT_PATH", dir.str().c_str(), 1);
  const auto config = testing::default_config();
  hal::MonotonicClock clock;
  hal::FreenectCamera kinect(config.kinect, hal::FreenectSettings{}, clock);
  REQUIRE_MESSAGE(kinect.open() == hal::HalStatus::kOk, kinect.last_error());
  hal::FrameBuffers ours, theirs;
  ours.allocate();
  theirs.allocate();
  auto f = ours.view();
  REQUIRE_MESSAGE(kinect.grab(f) == hal::HalStatus::kOk, kinect.last_error());
  CHECK(f.device_timestamp == 1000);
  CHECK(f.has_rgb);
  // libfreenect wrote into our disparity buffer (the raw NYU values), and the conversion matches replay's.
  CHECK(ours.disparity[0] <= hal::kInvalidDisparity);
  hal::ReplayRecording replay(dir.str(), config.kinect, nullptr);
  REQUIRE(replay.open() == hal::HalStatus::kOk);
  auto g = theirs.view();
  REQUIRE(replay.grab(g) == hal::HalStatus::kOk);
  CHECK(ours.disparity == theirs.disparity);
  CHECK(ours.depth_mm == theirs.depth_mm);
  CHECK(ours.rgb == theirs.rgb);
  CHECK(kinect.grab(f) == hal::HalStatus::kDeviceLost);
  CHECK(std::string(kinect.last_error()).find("Kinect 0 lost (freenect_process_events returned -1)") !=
        std::string::npos);
}

TEST_CASE("no Kinect at the configured index: a clear message, a counted fault, the loop goes on") {
  if (!fakenect_loaded()) return;
  TempDir dir("fakenect-none");
  record_frames(dir.str(), 2);
  ::setenv("FAKENECT_PATH", dir.str().c_str(), 1);
  const auto config = testing::default_config();
  hal::MonotonicClock clock;
  hal::FreenectSettings fs;
  fs.device_index = 1;  // fakenect has one device, index 0
  fs.reconnect_every = 3;
  hal::FreenectCamera kinect(config.kinect, fs, clock);
  CHECK(kinect.open() == hal::HalStatus::kDeviceLost);
  CHECK(std::string(kinect.last_error()) ==
        "libfreenect: no Kinect at device index 1 (1 found); check the USB cable and freenect.device_index in the config");
  testing::CameraRun run(kinect, 10);  // the loop's own rate on a virtual clock: no waiting in this test
  const auto& rt = run.rt;
  const auto& sink = run.sink;
  testing::check_seq(sink.text());
  CHECK(rt.cycles() == 10);
  CHECK(rt.frames() == 0);
  CHECK(rt.fault_count(loop::Fault::kDeviceLost) == 10);
  CHECK(rt.fault_count(loop::Fault::kStalled) == 2);  // cycles at 133 and 233 ms of 0-300 ms (watchdog 100 ms)
  CHECK(kinect.reconnect_attempts() == 1 + 3);        // open(), then every third grab
  CHECK(sink.text().find("no Kinect at device index 1") != std::string::npos);
}

TEST_CASE("a Kinect that vanishes mid-stream: frames, then counted faults and reconnection attempts") {
  if (!fakenect_loaded()) return;
  TempDir dir("fakenect-vanish");
  record_frames(dir.str(), 4);
  ::setenv("FAKENECT_PATH", dir.str().c_str(), 1);
  const auto config = testing::default_config();
  hal::MonotonicClock clock;
  hal::FreenectSettings fs;
  fs.reconnect_every = 2;
  hal::FreenectCamera kinect(config.kinect, fs, clock);
  REQUIRE(kinect.open() == hal::HalStatus::kOk);
  testing::CameraRun run(kinect, 12);
  const auto& rt = run.rt;
  const auto& sink = run.sink;
  testing::check_seq(sink.text());
  CHECK(rt.cycles() == 12);
  CHECK(rt.frames() == 4);
  CHECK(rt.fault_count(loop::Fault::kDeviceLost) == 8);
  CHECK(kinect.reconnect_attempts() >= 4);
  CHECK(sink.text().find("Kinect 0 lost (freenect_process_events returned -1); reconnecting every 2 grabs") !=
        std::string::npos);
}

TEST_CASE("a Kinect stream that stalls: the late frame is reported as a gap with the frames lost") {
  if (!fakenect_loaded()) return;
  TempDir dir("fakenect-stall");
  // fakenect replays the recorded gaps in real time: 400 ms of silence before frame 2.
  testing::record_sim(dir.str(), 4, false, 1000000, 2, 400000);
  ::setenv("FAKENECT_PATH", dir.str().c_str(), 1);
  const auto config = testing::default_config();
  hal::MonotonicClock clock;
  hal::FreenectCamera kinect(config.kinect, hal::FreenectSettings{}, clock);
  REQUIRE(kinect.open() == hal::HalStatus::kOk);
  testing::CameraRun run(kinect, 4);
  testing::check_seq(run.sink.text());
  CHECK(run.rt.frames() == 4);
  // The stall: frame 2 about 433 ms after frame 1, about 12 frames lost. (fakenect paces in real time, so
  // a loaded machine can add a small gap elsewhere; the stall must be there, once, and named.)
  CHECK(run.rt.fault_count(loop::Fault::kFrameGap) >= 1);
  const std::string text = run.sink.text();
  const auto at = text.find("\"message\":\"frame 2: ");
  REQUIRE(at != std::string::npos);
  const auto end = text.find('\n', at);
  const std::string message = text.substr(at, end - at);
  CHECK_MESSAGE((message.find("about 12 frames lost") != std::string::npos ||
                 message.find("about 13 frames lost") != std::string::npos), message);
}

TEST_CASE("taskrec-record's loop: a Kinect session recorded through libfreenect replays the same frames") {
  if (!fakenect_loaded()) return;
  TempDir dir("fakenect-record");
  record_frames(dir / "source", 8);
  ::setenv("FAKENECT_PATH", (dir / "source").c_str(), 1);
  std::ostringstream out, err;
  // The arguments taskrec-record passes (tools/record/record_main.cpp) for --kinect 0 --out DIR --frames 10.
  const int rc = app::run_taskrec({"--hal", "kinect", "--progress", "--device", "0", "--record", dir / "rec",
                                   "--frames", "10"},
                                  out, err, nullptr);
  REQUIRE_MESSAGE(rc == 0, err.str());
  CHECK(err.str().find("recording to " + (dir / "rec")) != std::string::npos);
  CHECK(out.str().find("frames 8 of 10 cycles") != std::string::npos);
  const auto config = testing::default_config();
  hal::ReplayRecording source(dir / "source", config.kinect, nullptr), copy(dir / "rec", config.kinect, nullptr);
  REQUIRE(source.open() == hal::HalStatus::kOk);
  REQUIRE_MESSAGE(copy.open() == hal::HalStatus::kOk, copy.last_error());
  CHECK(copy.frames() == 8);
  CHECK(copy.source() == "kinect");
  hal::FrameBuffers a, b;
  a.allocate();
  b.allocate();
  // The depth frames are the source's, in order. Each colour image is one of the source's, byte for byte,
  // but not always the one its replay pairs with that depth: fakenect plays its colour and depth streams in
  // real time on their own, so on a loaded machine the live callback may deliver the colour image of the
  // neighbouring frame with a depth frame.
  std::vector<std::vector<std::uint16_t>> source_depth;
  std::vector<std::vector<std::uint8_t>> source_rgb;
  for (int k = 0; k < 8; ++k) {
    auto fa = a.view();
    REQUIRE(source.grab(fa) == hal::HalStatus::kOk);
    source_depth.emplace_back(a.disparity.begin(), a.disparity.end());
    source_rgb.emplace_back(a.rgb.begin(), a.rgb.end());
  }
  for (int k = 0; k < 8; ++k) {
    auto fb = b.view();
    REQUIRE(copy.grab(fb) == hal::HalStatus::kOk);
    CHECK(std::equal(b.disparity.begin(), b.disparity.end(), source_depth[k].begin(), source_depth[k].end()));
    CHECK(std::find_if(source_rgb.begin(), source_rgb.end(), [&](const std::vector<std::uint8_t>& s) {
            return std::equal(s.begin(), s.end(), b.rgb.begin(), b.rgb.end());
          }) != source_rgb.end());
  }
  std::ostringstream o2, e2;
  CHECK(app::run_taskrec({"--device", "1"}, o2, e2, nullptr) == 2);
  CHECK(e2.str().find("--device is for --hal kinect") != std::string::npos);
}

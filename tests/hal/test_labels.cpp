// The label files of a recording (labels.txt, objects.txt): the round trip through the writer, one message
// naming the file and line for each kind of bad label, the recorder's labels from a hand-made truth, and a
// simulated recording that comes labelled, checked against the kitchen's geometry.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "hal/common/clocks.hpp"
#include "hal/fake/kitchen.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/labels.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tests/hal/test_support.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

namespace {

std::vector<std::uint64_t> frames_upto(std::uint64_t n) {
  std::vector<std::uint64_t> f(n);
  std::iota(f.begin(), f.end(), 0);
  return f;
}

// The error of reading labels.txt / objects.txt with these contents against frames 0..99.
std::string label_error(const std::string& labels, const std::string& views) {
  TempDir dir("labels_bad");
  if (!labels.empty()) std::ofstream(dir / "labels.txt") << labels;
  if (!views.empty()) std::ofstream(dir / "objects.txt") << views;
  hal::RecordingLabels out;
  std::string error;
  const hal::HalStatus s = hal::read_labels(dir.str(), frames_upto(100), out, error);
  if (s == hal::HalStatus::kOk) return "accepted";
  CHECK(error.find('\n') == std::string::npos);
  return error.substr(error.rfind('/') + 1);  // without the temporary folder
}

}  // namespace

TEST_CASE("labels round trip: what the writer writes reads back the same") {
  TempDir dir("labels_round");
  hal::RecordingLabels in;
  in.has_labels = in.has_views = true;
  in.task = "prepare_tea";
  in.segments = {{3, 40, hal::Gesture::kTake, "cup", 0}, {41, 41, hal::Gesture::kPoint, "", 0},
                 {50, 99, hal::Gesture::kPour, "tea_box", 0}};
  hal::ObjectView pixel, point;
  pixel.frame = 7, pixel.u = 639, pixel.v = 0, pixel.label = "cup";
  point.frame = 99, point.pixel = false, point.x = -0.37125f, point.y = 0.1f, point.z = 1.2345678f;
  point.label = "my_mug2";
  in.views = {pixel, point};
  std::string error;
  REQUIRE_MESSAGE(hal::write_labels(dir.str(), in, error), error);
  hal::RecordingLabels out;
  REQUIRE_MESSAGE(hal::read_labels(dir.str(), frames_upto(100), out, error) == hal::HalStatus::kOk, error);
  CHECK(out.has_labels);
  CHECK(out.has_views);
  CHECK(out.task == "prepare_tea");
  REQUIRE(out.segments.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(out.segments[k].first == in.segments[k].first);
    CHECK(out.segments[k].last == in.segments[k].last);
    CHECK(out.segments[k].gesture == in.segments[k].gesture);
    CHECK(out.segments[k].object == in.segments[k].object);
    CHECK(out.segments[k].line == k + 3);  // after the comment and the task line
  }
  REQUIRE(out.views.size() == 2);
  CHECK(out.views[0].pixel);
  CHECK(out.views[0].u == 639);
  CHECK(out.views[0].v == 0);
  CHECK(!out.views[1].pixel);
  CHECK(out.views[1].x == point.x);  // %.9g: exact
  CHECK(out.views[1].y == point.y);
  CHECK(out.views[1].z == point.z);
  CHECK(out.views[1].label == "my_mug2");
  // Absent files are no labels, not an error.
  TempDir empty("labels_none");
  REQUIRE(hal::read_labels(empty.str(), frames_upto(10), out, error) == hal::HalStatus::kOk);
  CHECK(!out.has_labels);
  CHECK(!out.has_views);
  // The writer refuses a name that would not read back as one word.
  in.views[0].label = "two words";
  CHECK(!hal::write_labels(dir.str(), in, error));
  CHECK(error.find("objects.txt: the label `two words`") == 0);
}

TEST_CASE("bad labels: one line naming the file and line for each kind") {
  const std::string task = "task prepare_tea\n";
  CHECK(label_error(task + "0 10 take cup\n# a comment\n\n11 20 pour cup\n", "") == "accepted");
  CHECK(label_error(task + "0 100 take cup\n", "") ==
        "labels.txt:2: frames 0 to 100 are not in the recording (its frames are 0 to 99)");
  CHECK(label_error(task + "0 10 wave cup\n", "") ==
        "labels.txt:2: unknown gesture `wave` (known: rest, take, release, cut, pour, point, stop, start)");
  CHECK(label_error(task + "0 1O take cup\n", "") == "labels.txt:2: `1O` is not a frame number");
  CHECK(label_error(task + "-1 10 take cup\n", "") == "labels.txt:2: `-1` is not a frame number");
  CHECK(label_error(task + "10 5 take cup\n", "") == "labels.txt:2: the segment ends (5) before it starts (10)");
  CHECK(label_error(task + "0 10 take cup\n10 12 pour cup\n", "") ==
        "labels.txt:3: the segment starts at 10, not after the one before, which ends at 10");
  CHECK(label_error(task + "0 10 take Cup\n", "") ==
        "labels.txt:2: object `Cup` is not a name of [a-z0-9_] (or `-` for none)");
  CHECK(label_error(task + "0 10 take\n", "") ==
        "labels.txt:2: expected `first_frame last_frame gesture object`, found 3 fields");
  CHECK(label_error("0 10 take cup\n", "") == "labels.txt: no `task NAME` line");
  CHECK(label_error(task + task, "") == "labels.txt:2: a second task line (a recording shows one task)");
  CHECK(label_error("task\n", "") == "labels.txt:1: expected `task NAME` (a name of [a-z0-9_], below 48 bytes)");
  CHECK(label_error("", "5 320 240 cup\n6 0.1 -0.2 0.9 kettle\n") == "accepted");
  CHECK(label_error("", "100 320 240 cup\n") ==
        "objects.txt:1: frame 100 is not in the recording (its frames are 0 to 99)");
  CHECK(label_error("", "5 640 240 cup\n") == "objects.txt:1: pixel `640 240` is not in the 640x480 colour image");
  CHECK(label_error("", "5 0.1 nan 0.9 cup\n") ==
        "objects.txt:1: point `0.1 nan 0.9` is not a finite point in front of the camera (metres, z > 0)");
  CHECK(label_error("", "5 0.1 0.2 -0.9 cup\n") ==
        "objects.txt:1: point `0.1 0.2 -0.9` is not a finite point in front of the camera (metres, z > 0)");
  CHECK(label_error("", "5 320 240\n") == "objects.txt:1: expected `frame u v label` or `frame x y z label`, found 3 fields");
  CHECK(label_error("", "5 320 240 cup!\n") == "objects.txt:1: label `cup!` is not a name of [a-z0-9_]");
  // A labels.txt that is not a regular file is refused without blocking.
  TempDir dir("labels_dir");
  std::filesystem::create_directory(dir.path / "labels.txt");
  hal::RecordingLabels out;
  std::string error;
  CHECK(hal::read_labels(dir.str(), frames_upto(10), out, error) != hal::HalStatus::kOk);
  CHECK(error.find("labels.txt") != std::string::npos);
}

TEST_CASE("the recorder labels a stream from its truth: segments of one gesture and object, views in sight") {
  TempDir dir("labels_writer");
  hal::FrameBuffers buffers;
  buffers.allocate();
  hal::RgbdFrame f = buffers.view();
  hal::RecordingWriter w;
  hal::RecordingInfo info;
  info.objects = {"cup", "kettle"};
  info.task = "make_tea";
  info.view_every = 4;
  info.min_view_pixels = 10;
  std::string error;
  REQUIRE_MESSAGE(w.open(dir.str(), info, error), error);
  // frame: gesture, object; frame 9 is dropped (never written) inside the pour.
  const struct {
    hal::Gesture g;
    int object;
  } script[12] = {{hal::Gesture::kRest, -1}, {hal::Gesture::kRest, -1}, {hal::Gesture::kTake, 0},
                  {hal::Gesture::kTake, 0},  {hal::Gesture::kTake, 0},  {hal::Gesture::kPoint, -1},
                  {hal::Gesture::kPour, 1},  {hal::Gesture::kPour, 1},  {hal::Gesture::kPour, 1},
                  {hal::Gesture::kPour, 1},  {hal::Gesture::kPour, 1},  {hal::Gesture::kTake, 1}};
  std::vector<std::uint64_t> written;
  for (std::uint64_t k = 0; k < 12; ++k) {
    if (k == 9) continue;
    hal::GroundTruth t;
    t.frame = k;
    t.gesture = script[k].g;
    t.gesture_object = script[k].object;
    t.view_pixels[0] = 50;                 // the cup is in sight
    t.view_u[0] = static_cast<std::int16_t>(100 + k), t.view_v[0] = 200;
    t.view_pixels[1] = 9;                  // the kettle shows fewer pixels than min_view_pixels
    f.number = k;
    f.time_us = static_cast<std::int64_t>(k) * 33333;
    REQUIRE(w.write(f, nullptr, &t) == hal::HalStatus::kOk);
    written.push_back(k);
  }
  REQUIRE(w.close());
  hal::RecordingLabels out;
  REQUIRE_MESSAGE(hal::read_labels(dir.str(), written, out, error) == hal::HalStatus::kOk, error);
  CHECK(out.task == "make_tea");
  REQUIRE(out.segments.size() == 4);
  CHECK(out.segments[0].first == 2);
  CHECK(out.segments[0].last == 4);
  CHECK(out.segments[0].gesture == hal::Gesture::kTake);
  CHECK(out.segments[0].object == "cup");
  CHECK(out.segments[1].first == 5);
  CHECK(out.segments[1].last == 5);
  CHECK(out.segments[1].object.empty());
  CHECK(out.segments[2].first == 6);
  CHECK(out.segments[2].last == 10);  // across the dropped frame
  CHECK(out.segments[2].object == "kettle");
  CHECK(out.segments[3].first == 11);  // closed by close()
  CHECK(out.segments[3].last == 11);
  REQUIRE(out.views.size() == 3);      // frames 0, 4, 8: the cup only
  CHECK(out.views[0].frame == 0);
  CHECK(out.views[1].frame == 4);
  CHECK(out.views[1].u == 104);
  CHECK(out.views[1].label == "cup");
  CHECK(out.views[2].frame == 8);
}

TEST_CASE("a simulated recording comes labelled: the script's segments, and views on the objects") {
  const io::RuntimeConfig config = testing::default_config();
  const hal::sim::Scenario scenario = testing::short_scenario();  // start 10, point 10, take cup 20, ...
  TempDir dir("labels_sim");
  constexpr std::uint64_t kFrames = 50;  // start 10, point 10, take cup 20, then 10 of release cup
  testing::SimRecording r;
  r.scenario = scenario;
  r.frames = kFrames;
  r.task = "prepare_tea";
  r.view_every = 15;
  testing::record_sim(dir.str(), r);
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us);  // its geometry, below
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  std::string error;
  hal::ReplayRecording replay(dir.str(), config.kinect, nullptr);
  REQUIRE_MESSAGE(replay.open() == hal::HalStatus::kOk, replay.last_error());
  const std::vector<std::uint64_t> frames = replay.frame_numbers();
  CHECK(frames == frames_upto(kFrames));
  hal::RecordingLabels labels;
  REQUIRE_MESSAGE(hal::read_labels(dir.str(), frames, labels, error) == hal::HalStatus::kOk, error);
  CHECK(labels.task == "prepare_tea");
  REQUIRE(labels.segments.size() == 4);
  CHECK(labels.segments[0].gesture == hal::Gesture::kStart);
  CHECK(labels.segments[0].first == 0);
  CHECK(labels.segments[0].last == 9);
  CHECK(labels.segments[1].gesture == hal::Gesture::kPoint);
  CHECK(labels.segments[1].first == 10);
  CHECK(labels.segments[1].last == 19);
  CHECK(labels.segments[2].gesture == hal::Gesture::kTake);
  CHECK(labels.segments[2].object == "cup");
  CHECK(labels.segments[2].first == 20);
  CHECK(labels.segments[2].last == 39);
  CHECK(labels.segments[3].gesture == hal::Gesture::kRelease);
  CHECK(labels.segments[3].object == "cup");
  CHECK(labels.segments[3].first == 40);
  CHECK(labels.segments[3].last == kFrames - 1);  // closed by close()
  // Views on frames 0, 15, 30, 45; each pixel lies on its object's image at home, by the kitchen's
  // geometry: within the projection of the object's largest half-extent around its projected centre.
  REQUIRE(!labels.views.empty());
  std::size_t per_frame[4] = {};
  for (const hal::ObjectView& v : labels.views) {
    REQUIRE(v.frame % 15 == 0);
    ++per_frame[v.frame / 15];
    std::size_t k = 0;
    while (k < hal::sim::kKitchenObjects && v.label != hal::sim::kObjects[k].name) ++k;
    REQUIRE(k < hal::sim::kKitchenObjects);
    const auto c = sim.renderer().to_camera(hal::sim::object_home(k, hal::sim::KitchenLayout{}));
    const double u = config.kinect.rgb.fx * c.x / c.z + config.kinect.rgb.cx;
    const double vv = config.kinect.rgb.fy * c.y / c.z + config.kinect.rgb.cy;
    const auto& h = hal::sim::kObjects[k].half;
    const double half = std::max({double{h.x}, double{h.y}, double{h.z}});
    const double reach = config.kinect.rgb.fx * half / (c.z - half);
    CHECK_MESSAGE(std::hypot(v.u - u, v.v - vv) <= reach, v.label, " at frame ", v.frame);
  }
  // Before the person reaches for the cup, every object that is not hard to see is in view.
  std::size_t seen = 0;
  for (std::size_t k = 0; k < hal::sim::kKitchenObjects; ++k) seen += scenario.hard_to_see[k] ? 0 : 1;
  CHECK(per_frame[0] == seen);
}

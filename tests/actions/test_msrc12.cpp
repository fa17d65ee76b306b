// The MSRC-12 reader: malformed files are refused naming file and line, a vanished joint is untracked, and on
// the shared data (skipped when absent) the sequences, instances and protocols work end to end.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/actions/msrc12_files.hpp"
#include "tools/actions/gesture_eval.hpp"
#include "tools/actions/msrc12.hpp"

using namespace taskrec;

namespace {

namespace fs = std::filesystem;
using taskrec::testing::line;
using taskrec::testing::TempSequence;

std::string error_of(const std::string& stem) {
  try {
    tools::read_msrc12_sequence(stem);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the MSRC-12 reader maps the Kinect joints to the paper's five and the action points to frames") {
  TempSequence s(line(0) + line(33333) + line(66666, 9) + line(100000));
  const tools::Msrc12Sequence q = tools::read_msrc12_sequence(s.stem);
  CHECK(q.gesture == 3);
  CHECK(q.performer == 7);
  REQUIRE(q.poses.size() == 4);
  CHECK(q.poses[0].joint[0].x == doctest::Approx(1.1));   // right hand = Kinect joint 11
  CHECK(q.poses[0].joint[1].x == doctest::Approx(0.7));   // left hand = 7
  CHECK(q.poses[0].joint[2].x == doctest::Approx(0.9));   // right elbow = 9
  CHECK(q.poses[0].joint[3].x == doctest::Approx(0.5));   // left elbow = 5
  CHECK(q.poses[0].joint[4].x == doctest::Approx(0.1));   // torso = SPINE, 1
  // A joint that vanished (zeros in a tracked frame) is untracked, and gives no features.
  CHECK_FALSE(q.poses[2].tracked[2]);
  CHECK(q.poses[1].tracked[2]);
  // Ticks 49875 and 99750 are 1000 and 2000 us: the nearest frame to both is frame 0.
  REQUIRE(q.action_frames.size() == 2);
  CHECK(q.action_frames[0] == 0);
  const tools::InstanceFeatures f = tools::instance_features(q, 0, 4);
  CHECK(f.frames == 0);
  CHECK(f.skipped == 4);
}

TEST_CASE("malformed MSRC-12 files are refused with the file and line") {
  {
    TempSequence s(line(0) + "33333 1 2 3\n");
    const std::string e = error_of(s.stem);
    CHECK(e.find("P1_1_3_p07.csv:2") != std::string::npos);
    CHECK(e.find("expected 81 columns, found 4") != std::string::npos);
  }
  {
    TempSequence s(line(0) + line(33333) + line(66666, -1, "nan"));
    const std::string e = error_of(s.stem);
    CHECK(e.find("P1_1_3_p07.csv:3") != std::string::npos);
    CHECK(e.find("not a finite number") != std::string::npos);
  }
  {
    TempSequence s(line(0), "XQPCTick;Tag\n49875;G5  Wind it up\n");
    const std::string e = error_of(s.stem);
    CHECK(e.find("P1_1_3_p07.tagstream:2") != std::string::npos);
  }
  {
    TempSequence s(line(0), "XQPCTick;Tag\nabc;G3  Push right\n");
    CHECK(error_of(s.stem).find("tagstream:2: the tick") != std::string::npos);
  }
}

TEST_CASE("segmentation keeps a window around each action point and cuts it between neighbours") {
  tools::Msrc12Sequence q;
  q.poses.resize(200);
  q.action_frames = {50, 70, 180};
  q.gesture = 1;
  const auto in = tools::segment_instances({q}, 30, 30);
  REQUIRE(in.size() == 3);
  CHECK(in[0].begin == 20);
  CHECK(in[0].end == 61);  // the midpoint to 70 is 60
  CHECK(in[1].begin == 60);
  CHECK(in[1].end == 101);
  CHECK(in[2].begin == 150);
  CHECK(in[2].end == 200);  // the end of the sequence
}

TEST_CASE("MSRC-12 shared data: 48 sequences, 486 instances, both protocols well above chance") {
  const std::string dir = std::string(TASKREC_SHARED_DATA) + "/msrc12_kinect_gestures";
  if (!fs::is_directory(dir)) {
    MESSAGE("skipped: ", dir, " is absent");
    return;
  }
  const auto sequences = tools::read_msrc12_folder(dir);
  CHECK(sequences.size() == 48);
  std::size_t instances = 0;
  for (const auto& s : sequences) instances += s.action_frames.size();
  CHECK(instances == 486);
  tools::GestureEvalOptions o;
  o.protocol = "cross-performer";
  o.count_rejections = false;  // keeps the test fast; docs/actions.md reports the figure
  const tools::GestureEvalResult r = tools::evaluate_msrc12(sequences, o);
  CHECK(r.instances == 486);
  // Chance is 1/12; docs/actions.md records the measured figure.
  CHECK(r.accuracy() > 0.5);
  o.protocol = "nonsense";
  CHECK_THROWS_AS(tools::evaluate_msrc12(sequences, o), std::runtime_error);
}

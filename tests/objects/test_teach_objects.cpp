// The recogniser taught from recordings only (taskrec-train-objects --recordings): simulated recordings
// labelled from the truth train a model that names the objects of another scenario's recording, and bad
// recordings or labels stop the training with one line naming the file and line.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "firmware_like/io/objects_model_io.hpp"
#include "tests/hal/test_support.hpp"
#include "tools/perception/recording_views.hpp"
#include "tools/perception/train_from_recordings.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

namespace {

// The first `frames` frames of a committed scenario, labelled from the truth.
testing::SimRecording recording(const std::string& name, std::size_t frames, const std::string& task,
                                std::uint32_t view_every) {
  testing::SimRecording r;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml",
                                    r.scenario, error), error);
  r.frames = frames;
  r.task = task;
  r.view_every = view_every;
  return r;
}

int train(const std::vector<std::string>& dirs, const std::string& out, std::string& report, std::string& error) {
  tools::RecordingTrainOptions o;
  o.dirs = dirs;
  o.config = std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml";
  o.out = out;
  std::ostringstream so, se;
  const int rc = tools::train_objects_from_recordings(o, so, se);
  report = so.str();
  error = se.str();
  return rc;
}

}  // namespace

TEST_CASE("objects taught from one simulated recording are named in another scenario's recording") {
  TempDir dir("teach_objects");
  // Frames 0-89 of prepare_tea_1 (6 labelled frames, a view of each object in sight on each).
  testing::record_sim(dir / "tea", recording("prepare_tea_1", 90, "prepare_tea", 15));
  std::string report, error;
  REQUIRE_MESSAGE(train({dir / "tea"}, dir / "model.yaml", report, error) == 0, error);
  INFO(report);
  CHECK(report.find("held-out accuracy: ") != std::string::npos);
  objects::ObjectModel model;
  REQUIRE_MESSAGE(io::load_objects_model(dir / "model.yaml", model, error), error);
  REQUIRE(model.classes == 10);  // every kitchen object was in sight
  // Another scenario, another seed: its own labels are the truth the taught model is scored against.
  testing::record_sim(dir / "food", recording("prepare_food", 31, "prepare_food", 15));
  const auto views = tools::views_from_recordings({dir / "food"}, testing::default_config());
  REQUIRE(views.size() >= 20);
  std::vector<float> x;
  std::vector<int> y;
  for (const auto& v : views) {
    x.insert(x.end(), v.descriptor, v.descriptor + objects::kDescriptorLength);
    int c = 0;
    while (c < static_cast<int>(model.classes) && v.label != model.names[c]) ++c;
    REQUIRE(c < static_cast<int>(model.classes));
    y.push_back(c);
  }
  tools::HeldOutReport held;
  REQUIRE(tools::evaluate_held_out(model, x, y, held));
  CHECK(static_cast<double>(held.right) >= 0.9 * static_cast<double>(held.scored));
}

TEST_CASE("bad recordings and labels stop the training with one line naming the file and line") {
  TempDir dir("teach_bad");
  testing::record_sim(dir / "r", recording("prepare_tea_1", 1, "", 0));
  std::string report, error;
  // No objects.txt.
  CHECK(train({dir / "r"}, dir / "m.yaml", report, error) == 2);
  CHECK(error == "taskrec-train-objects: " + (dir / "r") + "/objects.txt: absent (the labelled object views, docs/hal.md)\n");
  // A pixel on the wall above the table: no cluster there.
  std::ofstream(dir / "r/objects.txt") << "0 190 304 cup\n0 5 5 tea_box\n";
  CHECK(train({dir / "r"}, dir / "m.yaml", report, error) == 2);
  CHECK(error.find((dir / "r") + "/objects.txt:2: pixel (5, 5) of frame 0 is on no cluster") != std::string::npos);
  CHECK(std::count(error.begin(), error.end(), '\n') == 1);
  // One object only.
  std::ofstream(dir / "r/objects.txt") << "0 190 304 cup\n0 191 304 cup\n";
  CHECK(train({dir / "r"}, dir / "m.yaml", report, error) == 2);
  CHECK(error == "taskrec-train-objects: the recordings label 1 object, at least 2 are needed\n");
  // A frame the recording does not hold (read_labels).
  std::ofstream(dir / "r/objects.txt") << "7 190 304 cup\n";
  CHECK(train({dir / "r"}, dir / "m.yaml", report, error) == 2);
  CHECK(error.find("objects.txt:1: frame 7 is not in the recording (its frames are 0 to 0)") != std::string::npos);
  // An empty recording: an INDEX.txt that lists no frame.
  std::filesystem::create_directories(dir / "empty");
  std::ofstream(dir / "empty/INDEX.txt") << "";
  std::ofstream(dir / "empty/objects.txt") << "0 190 304 cup\n";
  CHECK(train({dir / "empty"}, dir / "m.yaml", report, error) == 2);
  CHECK(error == "taskrec-train-objects: " + (dir / "empty") + "/INDEX.txt: lists no depth frame (d-*.pgm)\n");
  // Not a recording.
  CHECK(train({dir / "nothing"}, dir / "m.yaml", report, error) == 2);
  CHECK(error == "taskrec-train-objects: " + (dir / "nothing") + ": not a recording folder\n");
}

// taskrec-dbn, run in-process: the event contract, the segmentation rule, bad input and bad models.
#include <doctest/doctest.h>

#include "tests/temp_path.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hal/frame.hpp"
#include "hal/replay/labels.hpp"
#include "hal/replay/recording_writer.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/dbn/dbn_cli.hpp"

using taskrec::tools::dbn_main;
using taskrec::tools::JsonValue;
using taskrec::tools::parse_json;

namespace {

const std::string kModel = std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml";

struct Run {
  int status = 0;
  std::string out, err;
  std::vector<JsonValue> events() const {
    std::vector<JsonValue> v;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) v.push_back(parse_json(line));
    return v;
  }
};

Run run(std::vector<std::string> args, const std::string& input = "") {
  std::istringstream in(input);
  std::ostringstream out, err;
  Run r;
  r.status = dbn_main(args, in, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

const std::string kTea1 =
    "take cup\nrelease cup\ntake boiler\npour boiler\nrelease boiler\ntake sugar_box\nrelease sugar_box\n"
    "take tea_box\nrelease tea_box\n";

bool lists(const JsonValue& list, const std::string& subtask) {
  for (const auto& e : list.array)
    if (e.at("subtask").string == subtask) return true;
  return false;
}

}  // namespace

TEST_CASE("filter: one step event per observation, in the documented schema") {
  const Run r = run({"filter", "--model", kModel}, kTea1);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto ev = r.events();
  REQUIRE(ev.size() == 9);
  for (std::size_t k = 0; k < ev.size(); ++k) {
    const JsonValue& e = ev[k];
    CHECK(e.at("type").string == "step");
    CHECK(e.at("seq").number == static_cast<double>(k));
    CHECK(e.at("t").number == static_cast<double>(k + 1));
    CHECK(e.at("task").object.size() == 3);
    double sum = 0.0;
    for (const auto& [name, p] : e.at("task").object) sum += p.number;
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(e.at("inconsistent").kind == JsonValue::Kind::kBool);
    CHECK(e.at("corrected").at("object").at("label").is_string());
    double last = 1.0;
    for (const auto& n : e.at("next").array) {  // most probable first, all above the report threshold
      CHECK(n.at("p").number <= last);
      CHECK(n.at("p").number > 0.05);
      last = n.at("p").number;
    }
    CHECK((e.at("recognized").kind == JsonValue::Kind::kNull) == (k < 7));
  }
  CHECK(ev[0].at("observed").at("action").string == "take");
  CHECK(ev[0].at("observed").at("object").string == "cup");
  CHECK(ev[7].at("recognized").string == "prepare_tea");
  CHECK(lists(ev[1].at("next"), "take tea_box"));
  CHECK(lists(ev[1].at("next"), "take coffee_box"));
  CHECK(lists(ev[4].at("next"), "nothing"));
  const auto& first = ev[1].at("next").array[0];
  CHECK(first.at("action").is_string());
  CHECK(first.at("object").is_string());
}

TEST_CASE("filter: the segmentation rule skips a repeated pair, soft evidence and unknown labels") {
  const Run r = run({"filter", "--model", kModel, "--engine", "bk"},
                    "take cup\n\n# a comment\ntake cup\n"
                    "{\"action\":{\"release\":0.8,\"take\":0.2},\"object\":{\"cup\":0.6,\"boiler\":0.4}}\n"
                    "take unknown\nnothing\n");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto ev = r.events();
  REQUIRE(ev.size() == 5);
  CHECK(ev[1].at("type").string == "skip");
  CHECK(ev[1].at("t").number == 1);
  CHECK(ev[1].at("seq").number == 1);
  CHECK(ev[2].at("type").string == "step");
  CHECK(ev[2].at("t").number == 2);
  CHECK(ev[2].at("observed").at("action").string == "release");
  CHECK(ev[3].at("observed").at("object").string == "unknown");
  CHECK(ev[3].at("corrected").at("object").at("label").is_string());
  CHECK(ev[4].at("observed").at("object").string == "none");
}

TEST_CASE("filter: a bad input line names the input and the line, exit status 2") {
  auto bad = [](const std::string& input) {
    const Run r = run({"filter", "--model", kModel}, input);
    CHECK(r.status == 2);
    return r.err;
  };
  CHECK(bad("take cup\ndrop cup\n") == "taskrec-dbn: <stdin>:2: unknown action `drop`\n");
  CHECK(bad("take kettle\n") == "taskrec-dbn: <stdin>:1: unknown object `kettle`\n");
  CHECK(bad("take\n") == "taskrec-dbn: <stdin>:1: expected `ACTION OBJECT` or a JSON object, found `take`\n");
  CHECK(bad("take cup now\n") ==
        "taskrec-dbn: <stdin>:1: expected `ACTION OBJECT` or a JSON object, found `take cup now`\n");
  CHECK(bad("{\"action\":\"take\"}\n") == "taskrec-dbn: <stdin>:1: missing field `object`\n");
  CHECK(bad("{\"action\":\"take\",\"object\":{\"cup\":-1}}\n") ==
        "taskrec-dbn: <stdin>:1: `object.cup` must be a non-negative number\n");
  CHECK(bad("{\"action\":\"take\",\"object\":{\"mug\":1}}\n") == "taskrec-dbn: <stdin>:1: unknown object `mug`\n");
  CHECK(bad("{\"action\":\"take\",\"object\":{\"cup\":0}}\n") ==
        "taskrec-dbn: <stdin>:1: `object` has no positive probability\n");
  CHECK(bad("{\"action\":\"take\",\"object\":\"cup\",\"x\":1}\n") == "taskrec-dbn: <stdin>:1: unknown field `x`\n");
  CHECK(bad("{\"action\":\"take\",\n") == "taskrec-dbn: <stdin>:1: column 18: expected a string key\n");
  // Events before the bad line were written: nothing is dropped silently.
  const Run r = run({"filter", "--model", kModel}, "take cup\ndrop cup\n");
  CHECK(r.events().size() == 1);
}

TEST_CASE("taskrec-dbn: a bad model, a missing file and bad usage exit with status 2 and say why") {
  const auto model = taskrec::testing::temp_path("cli_bad.yaml");
  std::ofstream(model) << "objects: [cup]\nactions: [take]\ntasks: [tea]\nsequences:\n  - name: a\n    task: tea\n"
                          "    steps: [take cup, take cup]\n";
  Run r = run({"filter", "--model", model.string()}, "take cup\n");
  CHECK(r.status == 2);
  CHECK(r.err == "taskrec-dbn: " + model.string() +
                     ":7: sequence `a`: `take cup` repeats the step before it (no subtask may repeat in adjacent "
                     "slices)\n");
  r = run({"filter", "--model", "/nonexistent.yaml"});
  CHECK(r.status == 2);
  CHECK(r.err == "taskrec-dbn: /nonexistent.yaml: cannot open file: No such file or directory\n");
  r = run({"filter", "--model", kModel, "--input", "/nonexistent.txt"});
  CHECK(r.status == 2);
  CHECK(r.err == "taskrec-dbn: /nonexistent.txt: cannot open file: No such file or directory\n");
  CHECK(run({"filter"}).status == 2);
  CHECK(run({"filter", "--model", kModel, "--engine", "fast"}).status == 2);
  CHECK(run({"filter", "--model", kModel, "--colour", "red"}).status == 2);
  CHECK(run({"dance"}).status == 2);
  CHECK(run({}).status == 2);
  CHECK(run({"--help"}).status == 0);
  CHECK(run({"predict", "--model", kModel, "--input", "-", "--steps", "0"}).status == 2);
}

TEST_CASE("predict: n-step marginals, the remaining sequence and the expected steps after a prefix") {
  const auto input = taskrec::testing::temp_path("prefix.txt");
  std::ofstream(input) << "take cup\nrelease cup\ntake tea_box\nrelease tea_box\ntake boiler\n";
  const Run r = run({"predict", "--model", kModel, "--input", input.string(), "--steps", "3"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const JsonValue p = parse_json(r.out);
  CHECK(p.at("t").number == 5);
  REQUIRE(p.at("steps").array.size() == 3);
  CHECK(p.at("steps").array[0].at("subtask").array[0].at("subtask").string == "pour boiler");
  CHECK(p.at("steps").array[1].at("subtask").array[0].at("subtask").string == "release boiler");
  // tea_2 continues pour, release boiler and ends: the most probable rest of the task.
  const auto& seq = p.at("remaining").at("sequence").array;
  REQUIRE(seq.size() == 2);
  CHECK(seq[0].string == "pour boiler");
  CHECK(seq[1].string == "release boiler");
  CHECK(p.at("remaining").at("task").string == "prepare_tea");
  CHECK(p.at("remaining").at("reached_nothing").boolean);
  // Two more steps and then, with 2/3 (tea_2, tea_3 end at the boiler), the end; otherwise sugar follows.
  const double expected = p.at("expected_steps_to_completion").number;
  CHECK(expected > 2.0);
  CHECK(expected < 6.0);
  CHECK(p.at("completion_tail").number < 1e-6);
}

TEST_CASE("paper: summary.json and the figures are written") {
  const auto dir = taskrec::testing::temp_path("paper_test");
  std::filesystem::remove_all(dir);
  const Run r = run({"paper", "--model", kModel, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::ifstream in(dir / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const JsonValue s = parse_json(text.str());
  CHECK(s.at("runs").array.size() == 6);
  for (const char* f : {"prepare_tea_1_exact_tasks.png", "prepare_tea_2_bk_prediction.png",
                        "prepare_food_exact_correction.png"}) {
    CHECK(std::filesystem::file_size(dir / f) > 1000);
  }
}

namespace {

// A recording of `frames` blank frames with labels.txt holding `task` and `segments` (docs/hal.md).
void labelled_recording(const std::string& dir, std::size_t frames, const std::string& task,
                        const std::vector<taskrec::hal::LabelSegment>& segments) {
  taskrec::hal::FrameBuffers b;
  b.allocate();
  taskrec::hal::RgbdFrame f = b.view();
  taskrec::hal::RecordingWriter w;
  taskrec::hal::RecordingInfo info;
  info.source = "kinect";
  std::string error;
  REQUIRE_MESSAGE(w.open(dir, info, error), error);
  for (std::size_t k = 0; k < frames; ++k) {
    f.number = k;
    f.time_us = static_cast<std::int64_t>(k) * 33333;
    REQUIRE(w.write(f, nullptr, nullptr) == taskrec::hal::HalStatus::kOk);
  }
  REQUIRE(w.close());
  taskrec::hal::RecordingLabels labels;
  labels.has_labels = true;
  labels.task = task;
  labels.segments = segments;
  REQUIRE_MESSAGE(taskrec::hal::write_labels(dir, labels, error), error);
}

}  // namespace

TEST_CASE("train --recordings: each recording's labels are one sequence of its task, control gestures left out") {
  using taskrec::hal::Gesture;
  const auto dir = taskrec::testing::temp_path("train_recordings");
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "tea").string(), b = (dir / "salad").string(), model = (dir / "m.yaml").string();
  labelled_recording(a, 12, "make_tea",
                     {{0, 1, Gesture::kStart, "", 0}, {2, 3, Gesture::kTake, "mug", 0}, {4, 5, Gesture::kPour, "kettle", 0},
                      {6, 7, Gesture::kPoint, "", 0}, {8, 11, Gesture::kRelease, "mug", 0}});
  labelled_recording(b, 6, "make_salad", {{0, 2, Gesture::kCut, "cucumber", 0}, {3, 5, Gesture::kTake, "bowl", 0}});
  const Run r = run({"train", "--recordings", a, b, "--out", model, "--choose", "off", "--calibrate", "0"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::ifstream in(model);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("tasks: [make_tea, make_salad]") != std::string::npos);
  CHECK(text.str().find("task: make_tea\n    steps: [take mug, pour kettle, release mug]") != std::string::npos);
  CHECK(text.str().find("task: make_salad\n    steps: [cut cucumber, take bowl]") != std::string::npos);
  // The model it wrote recognises its task from the steps.
  const Run f = run({"filter", "--model", model}, "take mug\npour kettle\n");
  CHECK(f.status == 0);
  CHECK(f.out.find("\"recognized\":\"make_tea\"") != std::string::npos);
  // Bad recordings: one line naming the file and line, status 2.
  std::ofstream(b + "/labels.txt") << "task make_salad\n# no object\n0 2 cut -\n";
  const Run no_object = run({"train", "--recordings", b, "--out", model});
  CHECK(no_object.status == 2);
  CHECK(no_object.err == "taskrec-dbn train: " + b + "/labels.txt:3: `cut` is a step of the task and needs its object\n");
  std::filesystem::remove(b + "/labels.txt");
  const Run absent = run({"train", "--recordings", b, "--out", model});
  CHECK(absent.status == 2);
  CHECK(absent.err.find(b + "/labels.txt: absent") != std::string::npos);
  const Run both = run({"train", "--recordings", a, "--corpus", "x.csv", "--out", model});
  CHECK(both.status == 2);
  CHECK(both.err.find("one of --corpus FILE.csv and --recordings DIR... is required") != std::string::npos);
  std::filesystem::remove_all(dir);
}

// Leave-one-subject-out on MSRC-12: the folds, the inner choice of settings that never sees the test
// subject, --save then --evaluate against in-memory scoring, and the tool's bad-input errors (exit 2).
// The real-data cases use two gestures of the shared subset and a small grid, so they stay fast; they are
// skipped when the data are absent.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "firmware_like/io/gesture_config.hpp"
#include "tests/actions/msrc12_files.hpp"
#include "tests/temp_path.hpp"
#include "tools/actions/gesture_eval.hpp"
#include "tools/actions/msrc12_cli.hpp"
#include "tools/common/json_reader.hpp"

using namespace taskrec;

namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(TASKREC_SHARED_DATA) + "/msrc12_kinect_gestures";

struct Run {
  int status = 0;
  std::string out, err;
};

Run run(const tools::Msrc12CliOptions& o) {
  std::ostringstream out, err;
  Run r;
  r.status = tools::msrc12_main(o, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// A folder of links to the shared files of gestures G1 (lift arms) and G3 (push right), all four subjects.
struct SubsetFolder {
  fs::path dir = testing::temp_path("msrc12_subset");
  SubsetFolder() {
    fs::create_directories(dir);
    for (const char* g : {"1", "3"}) {
      for (const char* p : {"06", "19", "21", "22"}) {
        for (const char* ext : {".csv", ".tagstream"}) {
          const std::string name = std::string("P1_1_") + g + "_p" + p + ext;
          fs::create_symlink(fs::path(kData) / name, dir / name);
        }
      }
    }
  }
  SubsetFolder(const SubsetFolder&) = delete;
  SubsetFolder& operator=(const SubsetFolder&) = delete;
  ~SubsetFolder() { fs::remove_all(dir); }
};

// Few Baum-Welch iterations and a two-candidate grid: the tests check the procedure, not the figure.
tools::GestureEvalOptions small_options() {
  tools::GestureEvalOptions o;
  o.training.max_iterations = 4;
  o.grid.states = {4, 6};
  o.grid.mixtures = {1};
  o.grid.variance_floor = {0.05};
  o.grid.smoothing = {1};
  o.count_rejections = false;
  return o;
}

}  // namespace

TEST_CASE("subject folds: each subject is the test subject exactly once, the inner folds never hold it") {
  const std::vector<tools::SubjectFold> folds = tools::subject_folds({22, 6, 19, 21, 6, 22});
  REQUIRE(folds.size() == 4);
  std::multiset<int> tested;
  for (const tools::SubjectFold& f : folds) {
    tested.insert(f.test);
    CHECK(f.train.size() == 3);
    CHECK(std::find(f.train.begin(), f.train.end(), f.test) == f.train.end());
    CHECK(std::is_sorted(f.train.begin(), f.train.end()));
    // The inner split: leave one training subject out, over the fold's training subjects only.
    const std::vector<tools::SubjectFold> inner = tools::subject_folds(f.train);
    REQUIRE(inner.size() == 3);
    std::set<int> inner_tested;
    for (const tools::SubjectFold& g : inner) {
      inner_tested.insert(g.test);
      CHECK(g.train.size() == 2);
      CHECK(g.test != f.test);
      CHECK(std::find(g.train.begin(), g.train.end(), f.test) == g.train.end());
    }
    CHECK(inner_tested == std::set<int>(f.train.begin(), f.train.end()));
  }
  CHECK(tested == std::multiset<int>{6, 19, 21, 22});
  CHECK(tools::subject_folds({}).empty());
}

TEST_CASE("the settings grid lists every combination, the smaller settings first") {
  tools::SettingsGrid g;
  g.states = {6, 8};
  g.mixtures = {1, 2};
  g.variance_floor = {0.05};
  g.smoothing = {1, 3};
  const auto c = tools::grid_candidates(g);
  REQUIRE(c.size() == 8);
  CHECK(c.front().states == 6);
  CHECK(c.front().mixtures == 1);
  CHECK(c.front().smoothing == 1);
  CHECK(c[1].smoothing == 3);
  CHECK(c.back().states == 8);
  CHECK(c.back().mixtures == 2);
}

TEST_CASE("leave-one-subject-out on two MSRC-12 gestures: folds, an inner choice blind to the test subject") {
  if (!fs::is_directory(kData)) {
    MESSAGE("skipped: ", kData, " is absent");
    return;
  }
  SubsetFolder subset;
  const auto sequences = tools::read_msrc12_folder(subset.dir.string());
  REQUIRE(sequences.size() == 8);
  const tools::GestureEvalOptions o = small_options();
  const tools::GestureEvalResult r = tools::evaluate_msrc12(sequences, o);
  REQUIRE(r.folds.size() == 4);
  CHECK(r.candidates == 2);
  std::size_t instances = 0, correct = 0;
  for (const tools::FoldReport& f : r.folds) {
    instances += f.instances;
    correct += f.correct;
    // The inner choice trained and scored on exactly the fold's training subjects.
    CHECK(f.selection_subjects == f.train);
    CHECK(std::find(f.train.begin(), f.train.end(), f.subject) == f.train.end());
    CHECK(f.inner_accuracy >= 0);
  }
  // The same choice as leave-one-subject-out over the training subjects' sequences alone: the test
  // subject's sequences can be removed without changing it (one fold, to keep the test fast).
  const tools::FoldReport& f = r.folds[2];
  std::vector<tools::Msrc12Sequence> without;
  for (const auto& s : sequences) {
    if (s.performer != f.subject) without.push_back(s);
  }
  const tools::Msrc12Models m = tools::train_msrc12_models(without, o);
  CHECK(m.subjects == f.train);
  CHECK(m.settings.states == f.settings.states);
  CHECK(m.inner_accuracy == f.inner_accuracy);
  CHECK(instances == r.instances);
  CHECK(correct == r.correct);
  CHECK(r.instances == 40 + 43);  // G1: 40 instances, G3: 43 (docs/actions.md's matrices)
  // Two gestures as unlike as lifting both arms and pushing right: far above chance (0.5).
  CHECK(r.accuracy() > 0.9);
  tools::GestureEvalOptions two = o;
  std::vector<tools::Msrc12Sequence> two_subjects;
  for (const auto& s : sequences) {
    if (s.performer == 6 || s.performer == 19) two_subjects.push_back(s);
  }
  CHECK_THROWS_AS(tools::evaluate_msrc12(two_subjects, two), std::runtime_error);
}

TEST_CASE("--save then --evaluate gives the accuracy of the same models scored in memory") {
  if (!fs::is_directory(kData)) {
    MESSAGE("skipped: ", kData, " is absent");
    return;
  }
  SubsetFolder subset;
  const fs::path file = testing::temp_path("msrc12_models.yaml");
  tools::Msrc12CliOptions o;
  o.dir = subset.dir.string();
  o.eval = small_options();
  o.save_path = file.string();
  o.run_protocol = false;
  o.json = true;
  const Run saved = run(o);
  INFO(saved.err);
  REQUIRE(saved.status == 0);
  const tools::JsonValue s = tools::parse_json(saved.out);
  CHECK(s.at("instances").number == 83);
  CHECK(s.at("subjects").array.size() == 4);

  io::GestureConfig config;
  std::string error;
  REQUIRE(io::load_gesture_config(file.string(), config, error));
  CHECK(config.names == std::vector<std::string>{"G1", "G3"});
  CHECK(config.models[0].states == static_cast<std::size_t>(s.at("settings").at("states").number));

  tools::Msrc12CliOptions e;
  e.dir = subset.dir.string();
  e.evaluate_path = file.string();
  e.json = true;
  const Run scored = run(e);
  INFO(scored.err);
  REQUIRE(scored.status == 0);
  const tools::JsonValue v = tools::parse_json(scored.out);

  const auto sequences = tools::read_msrc12_folder(subset.dir.string());
  const tools::Msrc12Models m = tools::train_msrc12_models(sequences, o.eval);
  const tools::GestureEvalResult in_memory = tools::score_msrc12(m.gestures, m.models, m.settings.smoothing,
                                                                 sequences, o.eval.before, o.eval.after);
  CHECK(v.at("instances").number == static_cast<double>(in_memory.instances));
  CHECK(v.at("accuracy").number == doctest::Approx(in_memory.accuracy()).epsilon(1e-9));
  CHECK(in_memory.accuracy() > 0.9);
  fs::remove(file);
}

TEST_CASE("--evaluate and --save: bad input is one line naming the file or field, exit 2") {
  testing::TempSequence data(testing::line(0) + testing::line(33333) + testing::line(66666) + testing::line(99999) +
                             testing::line(133332));
  const fs::path file = testing::temp_path("msrc12_bad_models.yaml");
  auto evaluate = [&](const std::string& dir, const std::string& text) {
    std::ofstream(file) << text;
    tools::Msrc12CliOptions o;
    o.dir = dir;
    o.evaluate_path = file.string();
    return run(o);
  };
  auto one_line = [](const Run& r) { return std::count(r.err.begin(), r.err.end(), '\n') == 1; };
  io::GestureConfig c;
  c.models = {actions::make_left_to_right(2, actions::kMotionFeatures, 5)};
  c.names = {"G1"};
  const std::string g1_only = io::gesture_config_to_yaml(c, "");
  {
    const Run r = evaluate("/nonexistent/msrc12", g1_only);
    CHECK(r.status == 2);
    CHECK(r.err.find("/nonexistent/msrc12: not a folder") != std::string::npos);
    CHECK(one_line(r));
  }
  {
    const fs::path empty = testing::temp_path("msrc12_empty");
    fs::create_directories(empty);
    const Run r = evaluate(empty.string(), g1_only);
    CHECK(r.status == 2);
    CHECK(r.err.find(empty.string() + ": no MSRC-12 sequence") != std::string::npos);
    fs::remove_all(empty);
  }
  {
    // The data hold G3, the file only a model of G1.
    const Run r = evaluate(data.dir.string(), g1_only);
    CHECK(r.status == 2);
    CHECK(r.err.find(file.string() + ": gestures.models: the data hold gesture G3, which has no model") !=
          std::string::npos);
    CHECK(one_line(r));
  }
  {
    c.names = {"take"};
    const Run r = evaluate(data.dir.string(), io::gesture_config_to_yaml(c, ""));
    CHECK(r.status == 2);
    CHECK(r.err.find("`take` is not an MSRC-12 gesture") != std::string::npos);
  }
  {
    const Run r = evaluate(data.dir.string(), "gestures:\n  features: 16\n  models: 3\n");
    CHECK(r.status == 2);
    CHECK(r.err.find(file.string() + ":3:") != std::string::npos);
    CHECK(r.err.find("gestures.models") != std::string::npos);
    CHECK(one_line(r));
  }
  {
    tools::Msrc12CliOptions o;
    o.dir = (data.dir / "missing").string();
    o.save_path = file.string();
    const Run r = run(o);
    CHECK(r.status == 2);
    CHECK(r.err.find("missing: not a folder") != std::string::npos);
  }
  {
    // One subject: no inner split to choose the settings by.
    tools::Msrc12CliOptions o;
    o.dir = data.dir.string();
    o.save_path = file.string();
    const Run r = run(o);
    CHECK(r.status == 2);
    CHECK(r.err.find("at least two subjects") != std::string::npos);
  }
  fs::remove(file);
}

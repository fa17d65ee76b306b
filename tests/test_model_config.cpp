// config/kitchen.yaml: it loads, the paper's statements about its training set hold, and malformed
// model files are refused with the file, the line and what is wrong.
#include <doctest/doctest.h>

#include "tests/temp_path.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "firmware_like/io/model_config.hpp"

using namespace taskrec;

namespace {

const std::string kKitchen = std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml";

io::ModelConfig load_kitchen() {
  io::ModelConfig cfg;
  std::string error;
  const bool ok = io::load_model_config(kKitchen, cfg, error);
  INFO(error);
  REQUIRE(ok);
  return cfg;
}

std::vector<std::string> steps_of(const io::ModelConfig& cfg, const io::NamedSequence& ns) {
  std::vector<std::string> out;
  for (std::uint32_t s : ns.sequence.subtasks) out.push_back(cfg.model.subtask_name(s));
  return out;
}

// The error for a model file whose text is `text`.
std::string error_for(const std::string& text) {
  const auto path = taskrec::testing::temp_path("bad_model.yaml");
  std::ofstream(path) << text;
  io::ModelConfig cfg;
  std::string error;
  CHECK_FALSE(io::load_model_config(path.string(), cfg, error));
  const std::string prefix = path.string() + ":";
  REQUIRE(error.rfind(prefix, 0) == 0);
  return error.substr(prefix.size());
}

const std::string kHead =
    "objects: [cup, boiler]\n"   // line 1
    "actions: [take, release]\n"  // line 2
    "tasks: [tea]\n";             // line 3

}  // namespace

TEST_CASE("kitchen model: vocabularies of the paper, three sequences per task, learned") {
  const io::ModelConfig cfg = load_kitchen();
  const auto& m = cfg.model;
  CHECK(m.tasks() == 3);
  CHECK(m.objects() == 11);  // ten objects and `none`
  CHECK(m.actions() == 5);   // take release pour cut, and `none`
  CHECK(m.subtask_name(m.nothing) == "nothing");
  for (std::size_t i = 0; i < m.tasks(); ++i) {
    CHECK(std::count_if(cfg.sequences.begin(), cfg.sequences.end(),
                        [&](const auto& ns) { return ns.sequence.task == i; }) == 3);
  }
  std::string detail;
  CHECK(m.validate(&detail) == Status::kOk);
}

TEST_CASE("kitchen model: every statement the paper makes about its training set holds") {
  const io::ModelConfig cfg = load_kitchen();
  const auto& m = cfg.model;
  const long tea = io::find_name(m.task_names, "prepare_tea"), coffee = io::find_name(m.task_names, "prepare_coffee"),
             food = io::find_name(m.task_names, "prepare_food");
  std::vector<std::vector<std::string>> teas, coffees;
  std::set<std::string> food_subtasks, other_subtasks;
  for (const auto& ns : cfg.sequences) {
    const auto steps = steps_of(cfg, ns);
    CHECK(steps.back() == "nothing");
    for (std::size_t k = 1; k < steps.size(); ++k) CHECK(steps[k] != steps[k - 1]);  // no adjacent repeat
    for (const auto& s : steps) {
      if (s == "nothing") continue;
      (static_cast<long>(ns.sequence.task) == food ? food_subtasks : other_subtasks).insert(s);
    }
    if (static_cast<long>(ns.sequence.task) == tea) teas.push_back(steps);
    if (static_cast<long>(ns.sequence.task) == coffee) coffees.push_back(steps);
  }
  SUBCASE("Prepare Tea I is one of the tea sequences") {
    const std::vector<std::string> tea1 = {"take cup",       "release cup",       "take boiler",
                                           "pour boiler",    "release boiler",    "take sugar_box",
                                           "release sugar_box", "take tea_box",   "release tea_box", "nothing"};
    CHECK(std::find(teas.begin(), teas.end(), tea1) != teas.end());
  }
  SUBCASE("tea and coffee sequences are identical until the tea or coffee box is taken") {
    auto prefix = [](const std::vector<std::string>& s, const std::string& box) {
      return std::vector<std::string>(s.begin(), std::find(s.begin(), s.end(), "take " + box));
    };
    for (const auto& t : teas) {
      CHECK(std::any_of(coffees.begin(), coffees.end(),
                        [&](const auto& c) { return prefix(c, "coffee_box") == prefix(t, "tea_box"); }));
    }
    for (const auto& c : coffees) {
      CHECK(std::any_of(teas.begin(), teas.end(),
                        [&](const auto& t) { return prefix(c, "coffee_box") == prefix(t, "tea_box"); }));
    }
  }
  SUBCASE("prepare food shares exactly two subtasks with the other tasks") {
    std::vector<std::string> shared;
    std::set_intersection(food_subtasks.begin(), food_subtasks.end(), other_subtasks.begin(), other_subtasks.end(),
                          std::back_inserter(shared));
    CHECK(shared == std::vector<std::string>{"release cup", "take cup"});
  }
  SUBCASE("two of the three tea sequences end with the boiler") {
    CHECK(std::count_if(teas.begin(), teas.end(), [](const auto& s) {
            return s[s.size() - 2].find("boiler") != std::string::npos;
          }) == 2);
  }
}

TEST_CASE("model file errors: one line naming the file, the line and what is wrong") {
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    task: tea\n    steps: [take cup, drop cup]\n") ==
        "7: sequence `a`: unknown action `drop`");
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    task: tea\n    steps: [take cup, take kettle]\n") ==
        "7: sequence `a`: unknown object `kettle`");
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    task: coffee\n    steps: [take cup]\n") ==
        "6: unknown task `coffee`");
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    task: tea\n    steps: []\n") ==
        "7: sequence `a`: empty sequence (`steps` needs at least one step)");
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    task: tea\n    steps: [take cup,\n      take cup]\n") ==
        "8: sequence `a`: `take cup` repeats the step before it (no subtask may repeat in adjacent slices)");
  CHECK(error_for(kHead +
                  "sequences:\n  - name: a\n    task: tea\n    steps: [take cup]\n"
                  "  - name: a\n    task: tea\n    steps: [take boiler]\n") ==
        "8: duplicate sequence name `a` (first at line 5)");
  CHECK(error_for("objects: [cup, cup]\nactions: [take]\ntasks: [tea]\nsequences:\n  - name: a\n    task: tea\n"
                  "    steps: [take cup]\n") == "1: duplicate name `cup` in `objects`");
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    steps: [take cup]\n") == "5: sequence `a`: missing field `task`");
  CHECK(error_for(kHead + "sequences:\n  - name: a\n    task: tea\n") == "5: sequence `a`: missing field `steps`");
  CHECK(error_for("objects: [cup]\ntasks: [tea]\nsequences: []\n") == "1: missing field `actions`");
  CHECK(error_for(kHead + "model:\n  alpha: -1\nsequences:\n  - name: a\n    task: tea\n    steps: [take cup]\n") ==
        "5: `alpha` = -1 is outside [1e-300, 1e+06]");
  CHECK(error_for(kHead + "model:\n  alpha: lots\nsequences:\n  - name: a\n    task: tea\n    steps: [take cup]\n") ==
        "5: `alpha` must be a number, found `lots`");
  CHECK(error_for(kHead + "colour: blue\nsequences:\n  - name: a\n    task: tea\n    steps: [take cup]\n") ==
        "4: unknown field `colour`");
  CHECK(error_for("objects: [none]\nactions: [take]\ntasks: [tea]\n") ==
        "1: `none` is reserved and cannot be listed in `objects`");
}

TEST_CASE("model file: model_to_yaml writes what load reads, to the same tables") {
  const io::ModelConfig cfg = load_kitchen();
  const std::string text = io::model_to_yaml(cfg);
  io::YamlNode root;
  std::string error;
  REQUIRE(io::parse_yaml(text, "round-trip", root, error));
  io::ModelConfig again;
  REQUIRE(io::model_from_yaml(root, "round-trip", again, error));
  const auto &a = cfg.model, &b = again.model;
  REQUIRE(a.task_names == b.task_names);
  REQUIRE(a.object_names == b.object_names);
  REQUIRE(a.action_names == b.action_names);
  REQUIRE(a.subtasks() == b.subtasks());
  CHECK(again.learn.alpha == cfg.learn.alpha);
  CHECK(again.recognition.recognized_threshold == cfg.recognition.recognized_threshold);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.tasks(); ++i)
    for (std::size_t s = 0; s < a.subtasks(); ++s) {
      CHECK(a.subtask_name(s) == b.subtask_name(s));
      worst = std::max(worst, std::fabs(a.initial(i, s) - b.initial(i, s)));
      for (std::size_t s2 = 0; s2 < a.subtasks(); ++s2)
        worst = std::max(worst, std::fabs(a.subtask_transition(i, s, s2) - b.subtask_transition(i, s, s2)));
      for (std::size_t j = 0; j < a.tasks(); ++j)
        worst = std::max(worst, std::fabs(a.task_transition(i, s, j) - b.task_transition(i, s, j)));
    }
  CHECK(worst == 0.0);
}

TEST_CASE("model file: observation channels learned from labelled classifier outputs") {
  const auto path = taskrec::testing::temp_path("outputs.yaml");
  std::ofstream(path) << kHead
                      << "model:\n  alpha: 1\n  object_outputs: [cup cup, cup boiler, boiler boiler]\n"
                         "sequences:\n  - name: a\n    task: tea\n    steps: [take cup, take boiler]\n";
  io::ModelConfig cfg;
  std::string error;
  REQUIRE(io::load_model_config(path.string(), cfg, error));
  // Labels none, cup, boiler; counts cup->cup 1, cup->boiler 1, boiler->boiler 1; alpha 1.
  const auto& ch = cfg.model.object_channel;
  CHECK(ch.probability(1, 1) == doctest::Approx(2.0 / 5.0));
  CHECK(ch.probability(1, 2) == doctest::Approx(2.0 / 5.0));
  CHECK(ch.probability(2, 2) == doctest::Approx(2.0 / 4.0));
  CHECK(ch.probability(0, 0) == doctest::Approx(1.0 / 3.0));
  CHECK(cfg.model.action_channel.matrix.empty());  // the default confusion level
  io::YamlNode root;
  REQUIRE(io::parse_yaml(io::model_to_yaml(cfg), "round-trip", root, error));
  io::ModelConfig again;
  REQUIRE(io::model_from_yaml(root, "round-trip", again, error));
  CHECK(again.model.object_channel.matrix == ch.matrix);
  CHECK(error_for(kHead + "model:\n  object_outputs: [cup mug]\nsequences:\n  - name: a\n    task: tea\n"
                          "    steps: [take cup]\n") == "5: `object_outputs`: unknown object `mug`");
  CHECK(error_for(kHead + "model:\n  action_outputs: [take]\nsequences:\n  - name: a\n    task: tea\n"
                          "    steps: [take cup]\n") == "5: `action_outputs` entries are `TRUE OBSERVED`, found `take`");
}

TEST_CASE("model file: a misspelt setting is refused, not silently left at its default") {
  CHECK(error_for(kHead + "model:\n  alpah: 0.1\nsequences:\n  - name: a\n    task: tea\n    steps: [take cup]\n") ==
        "5: unknown key `alpah` in `model` (known: alpha, task_switching, switch_rate, storage, precision, "
        "object_confusion, action_confusion, object_outputs, action_outputs, smoothing, backoff_scale, global_share, "
                  "restart_rate, unknown_prior, order, context_scale)");
  CHECK(error_for(kHead + "recognition:\n  threshold: 0.7\nsequences:\n  - name: a\n    task: tea\n"
                          "    steps: [take cup]\n")
            .rfind("5: unknown key `threshold` in `recognition`", 0) == 0);
  CHECK(error_for(kHead + "recognition:\n  prediction_steps: 2.5\nsequences:\n  - name: a\n    task: tea\n"
                          "    steps: [take cup]\n") == "5: `prediction_steps` must be an integer, found `2.5`");
}

TEST_CASE("model file: `precision` auto, double or single, and single needs sparse storage") {
  const std::string steps = "sequences:\n  - name: a\n    task: tea\n    steps: [take cup]\n";
  auto load = [&](const std::string& model, io::ModelConfig& cfg, std::string& error) {
    io::YamlNode root;
    REQUIRE(io::parse_yaml(kHead + model + steps, "p.yaml", root, error));
    return io::model_from_yaml(root, "p.yaml", cfg, error);
  };
  std::string error;
  io::ModelConfig cfg;
  REQUIRE(load("", cfg, error));
  CHECK(cfg.precision == io::PrecisionSetting::kAuto);
  CHECK(cfg.model.precision == dbn::Precision::kDouble);  // auto: a small model keeps double
  io::ModelConfig single;
  REQUIRE(load("model:\n  precision: single\n", single, error));
  CHECK(single.model.precision == dbn::Precision::kSingle);
  CHECK(single.model.validate() == Status::kOk);
  io::ModelConfig again;
  io::YamlNode root;
  REQUIRE(io::parse_yaml(io::model_to_yaml(single), "round-trip", root, error));
  REQUIRE(io::model_from_yaml(root, "round-trip", again, error));
  CHECK(again.precision == io::PrecisionSetting::kSingle);
  CHECK(again.model.precision == dbn::Precision::kSingle);
  CHECK(error_for(kHead + "model:\n  precision: half\n" + steps) == "5: `precision` is auto, double or single, found `half`");
  CHECK(error_for(kHead + "model:\n  storage: dense\n  precision: single\n" + steps) ==
        "6: `precision: single` needs sparse storage");
}

TEST_CASE("model file: `order: 2` learns the pair contexts and round-trips, order 1 and old files have none") {
  const std::string body =
      "sequences:\n  - name: a\n    task: tea\n    steps: [take cup, take boiler, release cup]\n"
      "  - name: b\n    task: tea\n    steps: [take cup, take boiler, release boiler]\n";
  const auto path = taskrec::testing::temp_path("order2_model.yaml");
  std::ofstream(path) << kHead + "model:\n  smoothing: witten_bell\n  order: 2\n  context_scale: 0.5\n" + body;
  io::ModelConfig cfg;
  std::string error;
  REQUIRE_MESSAGE(io::load_model_config(path.string(), cfg, error), error);
  CHECK(cfg.learn.order == 2);
  CHECK(cfg.learn.context_scale == 0.5);
  // (start, take cup), (take cup, take boiler), (take boiler, release cup), (take boiler, release boiler).
  CHECK(cfg.model.contexts.pairs() == 4);
  const std::string text = io::model_to_yaml(cfg);
  CHECK(text.find("  order: 2\n  context_scale: 0.5\n") != std::string::npos);
  io::YamlNode root;
  REQUIRE(io::parse_yaml(text, "round-trip", root, error));
  io::ModelConfig again;
  REQUIRE(io::model_from_yaml(root, "round-trip", again, error));
  CHECK(again.model.contexts.keep == cfg.model.contexts.keep);
  CHECK(again.model.contexts.listed_value == cfg.model.contexts.listed_value);
  // Without `order` (an older file), and with order 1: no contexts, and nothing written about them.
  std::ofstream(path) << kHead + "model:\n  smoothing: witten_bell\n" + body;
  REQUIRE(io::load_model_config(path.string(), cfg, error));
  CHECK(cfg.learn.order == 1);
  CHECK(cfg.model.contexts.empty());
  CHECK(io::model_to_yaml(cfg).find("order") == std::string::npos);
  CHECK(error_for(kHead + "model:\n  smoothing: witten_bell\n  order: 3\n" + body) == "6: `order` = 3 is outside [1, 2]");
  CHECK(error_for(kHead + "model:\n  smoothing: witten_bell\n  order: 1.5\n" + body) == "6: `order` is 1 or 2");
  CHECK(error_for(kHead + "model:\n  smoothing: add_alpha\n  order: 2\n" + body) ==
        "6: `order: 2` needs a back-off `smoothing`");
}

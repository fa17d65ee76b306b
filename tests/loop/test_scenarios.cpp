// The paper's scenarios end to end in simulation: the whole chain (rendered depth and colour ->
// segmentation and SVM, skeleton -> gesture HMMs and spotter, tracker, task DBN with correction) against
// the DBN fed the scenario's true (action, object) labels, the independent truth the issue names.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "firmware_like/app/scenario_config.hpp"
#include "tests/loop/loop_support.hpp"
#include "tests/temp_path.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/score/score_events.hpp"

using namespace taskrec;

namespace {

struct Reference {
  long first = -1;        // the first task recognised and its slice
  std::size_t first_slice = 0;
  long final = -1;        // the task recognised after the last slice
  std::vector<std::string> subtasks;  // "action object", in order
};

// What `taskrec-dbn filter` prints for the scenario's true labels: the same recogniser, hard evidence.
Reference reference(const hal::sim::Scenario& sc) {
  const auto& m = testing::kitchen_model();
  dbn::TaskRecognizer rec(m.model, m.recognition);
  Reference out;
  for (std::size_t k = 0; k < sc.steps; ++k) {
    const auto& s = sc.script[k];
    const long action = io::find_name(m.model.action_names, hal::kGestureNames[static_cast<std::size_t>(s.gesture)]);
    if (action < 0 || s.object < 0) continue;
    dbn::Evidence e;
    e.reset(m.model.objects(), m.model.actions());
    e.set_action(action);
    e.set_object(io::find_name(m.model.object_names, hal::sim::kObjects[static_cast<std::size_t>(s.object)].name));
    const auto r = rec.observe(e);
    REQUIRE(r.accepted);
    out.subtasks.push_back(std::string(hal::kGestureNames[static_cast<std::size_t>(s.gesture)]) + " " +
                           hal::sim::kObjects[static_cast<std::size_t>(s.object)].name);
    if (r.recognized >= 0 && out.first < 0) {
      out.first = r.recognized;
      out.first_slice = r.t;
    }
    out.final = r.recognized;
  }
  return out;
}

struct Run {
  testing::LoopRun loop;
  std::vector<tools::JsonValue> steps;
  tools::JsonValue stats;
  tools::EventScores scores;  // the observations against the scenario's truth (taskrec-score's)
};

Run run_file(const std::string& path) {
  hal::sim::Scenario sc;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(path, sc, error), error);
  Run r;
  r.loop = testing::run_sim(sc, "", nullptr, testing::default_config());
  for (const auto& line : testing::lines(r.loop.events)) {
    if (line.find("\"type\":\"step\"") != std::string::npos) r.steps.push_back(tools::parse_json(line));
  }
  r.stats = tools::parse_json(testing::lines(r.loop.events).back());
  const io::RuntimeConfig config = testing::default_config();
  hal::VirtualClock clock;
  hal::SimKitchen truth(sc, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
  REQUIRE(truth.open() == hal::HalStatus::kOk);
  r.scores = tools::score_events(testing::lines(r.loop.events), path, testing::kitchen_model().model, truth);
  return r;
}

Run run(const std::string& name) { return run_file(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml"); }

long task_index(const std::string& name) { return io::find_name(testing::kitchen_model().model.task_names, name); }

std::string first_recognized(const Run& r, std::size_t& slice) {
  for (const auto& s : r.steps) {
    if (s.at("recognized").is_string()) {
      slice = static_cast<std::size_t>(s.at("t").number);
      return s.at("recognized").string;
    }
  }
  return "";
}

// Right observations over the larger of the true subtasks and the scored observations (taskrec's summary).
double accuracy(const Run& r, std::size_t right) {
  const std::size_t den = std::max(r.scores.scores.true_subtasks, r.scores.scores.scored);
  return den ? static_cast<double>(right) / static_cast<double>(den) : 0.0;
}
double observation_accuracy(const Run& r) { return accuracy(r, r.scores.scores.correct); }
double corrected_accuracy(const Run& r) { return accuracy(r, r.scores.scores.corrected_correct); }

// `min_accuracy`: the 95 % (the tea scenarios and coffee reach it; docs/loop.md). `same_slice`: the
// first recognition at the reference's slice, which holds when no observation before it was missed.
void check_against_reference(const std::string& name, double min_accuracy, bool same_slice) {
  hal::sim::Scenario sc;
  std::string error;
  REQUIRE(io::load_scenario(std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml", sc, error));
  const Reference ref = reference(sc);
  const Run r = run(name);
  REQUIRE(r.stats.at("perception").string == "real");
  std::size_t slice = 0;
  const std::string first = first_recognized(r, slice);
  REQUIRE(ref.first >= 0);
  CHECK(first == testing::kitchen_model().model.task_names[static_cast<std::size_t>(ref.first)]);
  if (same_slice) CHECK(slice == ref.first_slice);
  CHECK(r.stats.at("task").at("recognized").string == sc.expected_task);
  CHECK(task_index(sc.expected_task) == ref.final);
  MESSAGE(name << ": observations right " << observation_accuracy(r) << ", after correction " << corrected_accuracy(r));
  CHECK(observation_accuracy(r) >= min_accuracy);
  CHECK(r.loop.allocations_after_start <= 0);
  // Each stage's own counts in its stats row (Stage::report()) against the events it wrote.
  std::size_t actions = 0, observations = 0;
  for (const std::string& line : testing::lines(r.loop.events)) {
    actions += line.rfind("{\"type\":\"action\"", 0) == 0;
    observations += line.rfind("{\"type\":\"observation\"", 0) == 0;
  }
  CHECK(r.stats.at("stages").at("gestures").at("spotted").number == static_cast<double>(actions));
  CHECK(r.stats.at("stages").at("task").at("observations").number == static_cast<double>(observations));
  CHECK(r.stats.at("stages").at("objects").at("segmentations").number > 0);
}

// The sugar box's release, which the spotter misses (nearly no motion), is inferred once and rightly: the
// hand rests, the table is looked at again, the box is there at a new place.
void check_inferred_release(const std::string& name) {
  const Run r = run(name);
  std::size_t n = 0;
  for (const auto& o : r.scores.observations) {
    if (o.source != "inferred") continue;
    ++n;
    CHECK(o.action == "release");
    CHECK(o.object == "sugar_box");
    CHECK(o.verdict.correct);
  }
  CHECK(n == 1);
  CHECK(r.stats.at("stages").at("task").at("inferred").number == 1);
}

}  // namespace

TEST_CASE("scenario prepare_tea_2 end to end: Prepare Tea II recognised by slice 3, as the DBN on the true labels") {
  check_against_reference("prepare_tea_2", 0.95, true);
  check_inferred_release("prepare_tea_2");
}

TEST_CASE("scenario prepare_tea_1 end to end: tea and coffee tied until the tea box is taken") {
  check_against_reference("prepare_tea_1", 0.95, true);
  check_inferred_release("prepare_tea_1");
  const Run r = run("prepare_tea_1");
  bool tea_box_seen = false;
  std::size_t tied = 0;
  for (const auto& s : r.steps) {
    tea_box_seen = tea_box_seen || s.at("corrected").at("object").at("label").string == "tea_box";
    const double tea = s.at("task").at("prepare_tea").number, coffee = s.at("task").at("prepare_coffee").number;
    if (!tea_box_seen) {
      // Soft evidence from the classifiers gives tea_box and coffee_box slightly different small
      // probabilities, so the tie is to 0.02, not exact as with hard labels.
      CHECK_MESSAGE(std::abs(tea - coffee) < 0.02, "t=" << s.at("t").number);
      ++tied;
    } else {
      CHECK(tea > coffee);  // and prepare_tea is recognised at the end (check_against_reference)
    }
  }
  CHECK(tied >= 5);  // take cup .. release boiler (and take, release sugar_box when they are spotted)
  CHECK(tea_box_seen);
}

TEST_CASE("a take made with the hand still full observes the missed release first") {
  // The sugar box's release (no event: nearly no motion) straight before the cup's take, no rest between.
  const std::string path = testing::temp_path("scenario_full_hand.yaml").string();
  {
    std::ofstream f(path);
    f << "name: full_hand\ntask: prepare_tea\nseed: 3\n"
         "script: [start, rest, point, take sugar_box, release sugar_box, take cup, release cup, rest, stop]\n";
  }
  const Run r = run_file(path);
  std::remove(path.c_str());
  std::vector<std::string> seen;
  for (const auto& o : r.scores.observations) {
    seen.push_back(o.source + " " + o.action + " " + o.object);
    CHECK(o.verdict.correct);
  }
  const std::vector<std::string> expected = {"gesture take sugar_box", "inferred release sugar_box", "gesture take cup",
                                             "gesture release cup"};
  CHECK(seen == expected);
}

TEST_CASE("scenario prepare_coffee_milk end to end: Prepare Coffee with milk, as the DBN on the true labels") {
  check_against_reference("prepare_coffee_milk", 0.95, true);
}

TEST_CASE("scenario prepare_food end to end: the knife the sensor cannot see is restored by the DBN's correction") {
  const Run r = run("prepare_food");
  CHECK(r.stats.at("task").at("recognized").string == "prepare_food");
  // The objects module never sees the knife...
  for (const auto& line : testing::lines(r.loop.events)) {
    if (line.find("\"type\":\"objects\"") != std::string::npos) CHECK(line.find("\"knife\"") == std::string::npos);
  }
  // ... yet the slices of the knife's subtasks come out corrected to it: the take's object is unknown and
  // the DBN's correction makes it the knife, which the hand then holds (the feedback), so the cut and the
  // release are observed with the knife. The knife is never observed before a correction named it.
  std::size_t knife_slices = 0, observed_knife = 0;
  bool corrected_to_knife = false;
  for (const auto& s : r.steps) {
    const std::string corrected = s.at("corrected").at("object").at("label").string;
    const bool observed = s.at("observed").at("object").string == "knife";
    CHECK_MESSAGE((!observed || corrected_to_knife), "t=" << s.at("t").number << ": knife observed before any correction");
    corrected_to_knife = corrected_to_knife || corrected == "knife";
    knife_slices += corrected == "knife";
    observed_knife += observed;
  }
  CHECK(corrected_to_knife);
  CHECK(knife_slices >= 3);    // take knife, cut knife, release knife
  CHECK(observed_knife >= 1);  // the held knife's cut (and release)
  MESSAGE("prepare_food: observations right " << observation_accuracy(r) << ", after correction "
                                              << corrected_accuracy(r));
  // The 95 % after the DBN's correction (9 of 9 measured; 7 of 9 before it: the take of the unseen
  // knife is unknown, the board's release is spotted as cut).
  CHECK(corrected_accuracy(r) >= 0.95);
}

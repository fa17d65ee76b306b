// The back-off learning against hand counts, and the scoring of the open-world experiments (unknown task,
// switching, execution errors) on hand-made corpora whose answers are known.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "algo/dbn/filter.hpp"
#include "algo/dbn/learn.hpp"
#include "tools/eval/eval.hpp"
#include "tools/eval/experiments.hpp"
#include "tools/eval/metrics.hpp"

using namespace taskrec;
using namespace taskrec::dbn;
using doctest::Approx;

namespace {
corpus::Sequence sequence(const std::string& id, const std::string& task, const std::string& group,
                          const std::vector<std::string>& objects) {
  corpus::Sequence s;
  s.id = id;
  s.task = task;
  s.group = group;
  for (const std::string& o : objects) s.steps.push_back({"take", o});
  return s;
}
}  // namespace

TEST_CASE("back-off CPT: every row P(S | s, T) and P(T | T', s) sums to one, both smoothings, with unknown") {
  std::mt19937_64 rng(5);
  for (Smoothing smoothing : {Smoothing::kWittenBell, Smoothing::kDeletedInterpolation}) {
    CAPTURE(to_string(smoothing));
    TaskModel m;
    m.object_names = {"none"};
    m.action_names = {"none"};
    m.subtask_action = {0};
    m.subtask_object = {0};
    for (std::uint16_t k = 1; k <= 12; ++k) {
      m.object_names.push_back(std::string("o").append(std::to_string(k)));
      m.subtask_action.push_back(1);
      m.subtask_object.push_back(k);
    }
    m.action_names.push_back("a");
    m.task_names = {"t0", "t1", "t2"};
    std::vector<TrainingSequence> seqs;
    for (int q = 0; q < 40; ++q) {
      TrainingSequence s;
      s.task = static_cast<std::size_t>(q % 3);
      for (int t = 0; t < 6; ++t) s.subtasks.push_back(std::uniform_int_distribution<std::uint32_t>(1, 8 + static_cast<std::uint32_t>(s.task))(rng));
      s.subtasks.push_back(0);
      seqs.push_back(s);
    }
    LearnOptions o;
    o.smoothing = smoothing;
    o.unknown_prior = 0.05;
    o.restart_rate = 0.01;
    o.switch_rate = 0.001;
    std::string detail;
    REQUIRE_MESSAGE(learn_by_counting(seqs, o, m, &detail) == Status::kOk, detail);
    REQUIRE(m.tasks() == 4);
    CHECK(m.task_names.back() == "unknown");
    CHECK(m.task_prior[3] == Approx(0.05));
    double worst = 0, worst_joint = 0;
    for (std::size_t i = 0; i < m.tasks(); ++i)
      for (std::size_t s = 0; s < m.subtasks(); ++s) {
        double row = 0, task_row = 0, joint = 0;
        for (std::size_t s2 = 0; s2 < m.subtasks(); ++s2) {
          row += m.subtask_transition(i, s, s2);
          for (std::size_t j = 0; j < m.tasks(); ++j) joint += m.joint_transition(i, s, j, s2);
        }
        for (std::size_t j = 0; j < m.tasks(); ++j) task_row += m.task_transition(i, s, j);
        worst = std::max({worst, std::fabs(row - 1.0), std::fabs(task_row - 1.0)});
        worst_joint = std::max(worst_joint, std::fabs(joint - 1.0));
      }
    CHECK(worst <= 1e-9);
    CHECK(worst_joint <= 1e-9);
    // Subtasks 10..12 never occur: every task still gives them some mass (back-off to the uniform share).
    for (std::size_t i = 0; i < m.tasks(); ++i) CHECK(m.subtask_transition(i, 1, 12) > 0.0);
  }
}

TEST_CASE("auroc: the Mann-Whitney count by hand, ties half") {
  CHECK(eval::auroc(std::vector<double>{0.9, 0.4}, std::vector<double>{0.5, 0.1}) == Approx(0.75));
  CHECK(eval::auroc(std::vector<double>{0.5}, std::vector<double>{0.5}) == Approx(0.5));
  CHECK(eval::auroc(std::vector<double>{2, 3}, std::vector<double>{1}) == Approx(1.0));
  CHECK(std::isnan(eval::auroc(std::vector<double>{}, std::vector<double>{1})));
}

namespace {
// Three tasks over six objects: A takes p q r, B takes u v w, C mixes them (p v r u): neither A nor B.
eval::Fold hand_fold() {
  eval::Fold f;
  f.name = "hand";
  f.train.source = "hand train";
  f.test.source = "hand test";
  for (int k = 0; k < 6; ++k) {
    const std::string g = std::string("g").append(std::to_string(k));
    f.train.sequences.push_back(sequence(std::string("a").append(g), "A", g, {"p", "q", "r"}));
    f.train.sequences.push_back(sequence(std::string("b").append(g), "B", g, {"u", "v", "w"}));
    f.train.sequences.push_back(sequence(std::string("c").append(g), "C", g, {"p", "v", "r", "u"}));
  }
  f.test.sequences.push_back(sequence("at", "A", "t", {"p", "q", "r"}));
  f.test.sequences.push_back(sequence("bt", "B", "t", {"u", "v", "w"}));
  f.test.sequences.push_back(sequence("ct", "C", "t", {"p", "v", "r", "u"}));
  return f;
}
}  // namespace

TEST_CASE("unknown task scoring: each task left out scores a higher p(unknown) than the known ones") {
  corpus::TrainSettings s;
  s.learn.unknown_prior = 0.05;
  eval::UnknownTaskScores scores;
  eval::unknown_task_fold(hand_fold(), s, scores);
  // Each of the three tasks left out once: one positive and two negatives each.
  REQUIRE(scores.positive.size() == 3);
  REQUIRE(scores.negative.size() == 6);
  const auto r = scores.result();
  CHECK(r.auroc == Approx(1.0));
  CHECK(r.false_unknown_rate == Approx(0.0));
}

TEST_CASE("switch scoring: A then B joined, B is on top from its first step, and single tasks lose nothing") {
  eval::Fold f = hand_fold();
  corpus::TrainSettings s;
  s.learn.restart_rate = 0.001;
  eval::SwitchScores scores;
  eval::switch_fold(f, s, 20, 3, scores);
  const auto r = scores.result();
  CHECK(r.streams == 20);
  CHECK(r.accuracy_after_switch == Approx(1.0));
  // B's first step u: A and C never start with it; C has u only last, so a restart into B wins at once
  // unless the first sequence was C's (p v r u ... then u again). Within two steps in every stream.
  CHECK(r.mean_steps_to_recognise_second <= 2.0);
  CHECK(r.recognised_share == Approx(1.0));
  CHECK(r.single_task_loss == Approx(0.0));
}

TEST_CASE("error injection and scoring: swaps and insertions by hand, their surprise above the correct steps'") {
  const std::vector<corpus::Sequence> test = {sequence("s", "A", "g", {"p", "q", "r", "s"})};
  const std::vector<corpus::Sequence> donors = {sequence("d", "B", "h", {"u"})};
  // Rate 1: every eligible position. Swap: (p q) exchanged, then (r s).
  auto swapped = eval::inject_errors(test, donors, eval::ErrorKind::kSwap, 1.0, 1);
  REQUIRE(swapped.size() == 1);
  std::vector<std::string> objects;
  for (const auto& st : swapped[0].sequence.steps) objects.push_back(st.object);
  CHECK(objects == std::vector<std::string>{"q", "p", "s", "r"});
  CHECK(swapped[0].erroneous == std::vector<bool>{true, true, true, true});
  // Insertion: u (the only donor step of another task) before every step.
  auto inserted = eval::inject_errors(test, donors, eval::ErrorKind::kInsertion, 1.0, 1);
  objects.clear();
  for (const auto& st : inserted[0].sequence.steps) objects.push_back(st.object);
  CHECK(objects == std::vector<std::string>{"u", "p", "u", "q", "u", "r", "u", "s"});
  CHECK(inserted[0].erroneous == std::vector<bool>{true, false, true, false, true, false, true, false});
  // Deletion: q left out (p, r kept), then s is the last: r is where the sequence goes wrong.
  auto deleted = eval::inject_errors(test, donors, eval::ErrorKind::kDeletion, 1.0, 1);
  objects.clear();
  for (const auto& st : deleted[0].sequence.steps) objects.push_back(st.object);
  CHECK(objects == std::vector<std::string>{"p", "r", "s"});
  CHECK(deleted[0].erroneous == std::vector<bool>{false, true, false});

  // Scored on the hand fold: an inserted step of another task is far more surprising than the rest.
  std::array<eval::ErrorScores, 3> scores;
  corpus::TrainSettings s;
  eval::errors_fold(hand_fold(), s, 0.3, 3.0, 7, scores);
  const auto insertion = scores[static_cast<std::size_t>(eval::ErrorKind::kInsertion)].result();
  REQUIRE(insertion.errors > 0);
  CHECK(insertion.auroc >= 0.9);
  CHECK(insertion.recall > 0.5);
}

TEST_CASE("the deviation threshold comes from the training data and lies between the typical surprises") {
  corpus::Corpus train = hand_fold().train;
  corpus::TrainSettings s;
  const double threshold = eval::calibrate_deviation(train, s, 0.2, 1);
  CHECK(threshold > 0.0);
  CHECK(threshold < 20.0);
}

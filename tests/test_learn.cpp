// Learning by counting, against tables computed by hand for a training set small enough to count on paper.
#include <doctest/doctest.h>

#include "algo/dbn/learn.hpp"

using namespace taskrec;
using namespace taskrec::dbn;
using doctest::Approx;

namespace {
// Objects {none, x}, actions {none, a, b}, tasks {t0, t1}; subtasks nothing = 0, (a x) = 1, (b x) = 2.
TaskModel vocabulary() {
  TaskModel m;
  m.task_names = {"t0", "t1"};
  m.object_names = {"none", "x"};
  m.action_names = {"none", "a", "b"};
  m.subtask_action = {0, 1, 2};
  m.subtask_object = {0, 1, 1};
  m.nothing = 0;
  return m;
}
}  // namespace

TEST_CASE("learn_by_counting: add-alpha tables equal the hand count, in both storages") {
  // t0: (a x) (b x) nothing;  t0: (a x) nothing;  t1: (b x) (a x) nothing.  alpha = 0.5.
  const std::vector<TrainingSequence> seqs = {{0, {1, 2, 0}}, {0, {1, 0}}, {1, {2, 1, 0}}};
  TaskModel m = vocabulary();
  LearnOptions o;
  o.smoothing = Smoothing::kAddAlpha;
  o.alpha = 0.5;
  o.object_confusion = 0.1;
  o.action_confusion = 0.2;
  std::string detail;
  REQUIRE(learn_by_counting(seqs, o, m, &detail) == Status::kOk);
  for (Storage storage : {Storage::kSparse, Storage::kDense}) {
    CAPTURE(to_string(storage));
    REQUIRE(convert_storage(m, storage) == Status::kOk);
    // P(T1): (2 + .5) / (3 + 1), (1 + .5) / 4
    CHECK(m.task_prior[0] == Approx(0.625));
    CHECK(m.task_prior[1] == Approx(0.375));
    // P(S1 | t0): first subtasks 1, 1 -> (2 + .5) / (2 + 1.5); P(S1 | t1): first 2 -> 1.5 / 2.5
    CHECK(m.initial(0, 1) / m.task_prior[0] == Approx(2.5 / 3.5));
    CHECK(m.initial(0, 2) / m.task_prior[0] == Approx(0.5 / 3.5));
    CHECK(m.initial(1, 2) / m.task_prior[1] == Approx(1.5 / 2.5));
    CHECK(m.initial(1, 0) / m.task_prior[1] == Approx(0.5 / 2.5));
    // P(S | S'=1, t0): 1->2 once, 1->0 once: n = 2
    CHECK(m.subtask_transition(0, 1, 2) == Approx(1.5 / 3.5));
    CHECK(m.subtask_transition(0, 1, 0) == Approx(1.5 / 3.5));
    CHECK(m.subtask_transition(0, 1, 1) == Approx(0.5 / 3.5));
    // P(S | S'=2, t0): 2->0 once
    CHECK(m.subtask_transition(0, 2, 0) == Approx(1.5 / 2.5));
    CHECK(m.subtask_transition(0, 2, 1) == Approx(0.5 / 2.5));
    // From `nothing` nothing was seen: uniform.
    CHECK(m.subtask_transition(0, 0, 1) == Approx(1.0 / 3.0));
    // t1: 2->1, 1->0
    CHECK(m.subtask_transition(1, 2, 1) == Approx(1.5 / 2.5));
    CHECK(m.subtask_transition(1, 1, 0) == Approx(1.5 / 2.5));
    CHECK(m.subtask_transition(1, 1, 2) == Approx(0.5 / 2.5));
    // P(T | T'=t0, S): into 2 once, into 0 twice, into 1 never (t >= 2 only).
    CHECK(m.task_transition(0, 2, 0) == Approx(1.5 / 2.0));
    CHECK(m.task_transition(0, 2, 1) == Approx(0.5 / 2.0));
    CHECK(m.task_transition(0, 0, 0) == Approx(2.5 / 3.0));
    CHECK(m.task_transition(0, 1, 0) == Approx(0.5));
    CHECK(m.task_transition(1, 1, 1) == Approx(0.75));
    CHECK(m.task_transition(1, 0, 1) == Approx(0.75));
    CHECK(m.task_transition(1, 2, 1) == Approx(0.5));
    // Observation channels: the default confusion model.
    CHECK(m.object_channel.probability(1, 1) == Approx(0.9));
    CHECK(m.object_channel.probability(1, 0) == Approx(0.1));
    CHECK(m.action_channel.probability(2, 2) == Approx(0.8));
    CHECK(m.action_channel.probability(2, 1) == Approx(0.1));
    CHECK(m.validate(&detail) == Status::kOk);
  }
}

TEST_CASE("learn_by_counting: refuses what it cannot count") {
  TaskModel m = vocabulary();
  LearnOptions o;
  o.smoothing = Smoothing::kAddAlpha;
  std::string detail;
  CHECK(learn_by_counting(std::vector<TrainingSequence>{{0, {}}}, o, m, &detail) == Status::kInvalidArgument);
  CHECK(detail == "an empty training sequence");
  CHECK(learn_by_counting(std::vector<TrainingSequence>{{2, {1, 0}}}, o, m, &detail) == Status::kInvalidArgument);
  CHECK(learn_by_counting(std::vector<TrainingSequence>{{0, {7, 0}}}, o, m, &detail) == Status::kInvalidArgument);
  o.alpha = 0.0;
  CHECK(learn_by_counting(std::vector<TrainingSequence>{{0, {1, 0}}}, o, m, &detail) == Status::kInvalidArgument);
}

TEST_CASE("learn_label_channel: the confusion matrix of labelled classifier outputs") {
  const std::vector<LabelledOutput> outputs = {{0, 0}, {0, 1}, {1, 1}};
  LabelChannel ch;
  REQUIRE(learn_label_channel(3, outputs, 1.0, ch) == Status::kOk);
  CHECK(ch.probability(0, 0) == Approx(0.4));
  CHECK(ch.probability(0, 1) == Approx(0.4));
  CHECK(ch.probability(0, 2) == Approx(0.2));
  CHECK(ch.probability(1, 1) == Approx(0.5));
  CHECK(ch.probability(1, 0) == Approx(0.25));
  CHECK(ch.probability(2, 2) == Approx(1.0 / 3.0));
  // likelihood(): out[l] = sum_o P(o | l) v[o]
  const double v[3] = {0.0, 1.0, 0.5};
  double out[3];
  ch.likelihood(v, out);
  CHECK(out[0] == Approx(0.4 + 0.1));
  CHECK(out[1] == Approx(0.5 + 0.125));
  CHECK(out[2] == Approx(0.5));
  CHECK(learn_label_channel(3, std::vector<LabelledOutput>{{3, 0}}, 1.0, ch) == Status::kInvalidArgument);
}

TEST_CASE("learn_by_counting: pooled task switching ties every task row to one counted rate") {
  // The same three sequences: five transitions (t >= 2: 1-2, 2-0; 1-0; 2-1, 1-0), none switching;
  // alpha = 0.5: sigma = 0.5 / (5 + 1) = 1/12, so P(stay) = 11/12 and the |T| - 1 = 1 other task 1/12.
  const std::vector<TrainingSequence> seqs = {{0, {1, 2, 0}}, {0, {1, 0}}, {1, {2, 1, 0}}};
  TaskModel m = vocabulary();
  LearnOptions o;
  o.smoothing = Smoothing::kAddAlpha;
  o.alpha = 0.5;
  o.task_switching = TaskSwitching::kPooled;
  std::string detail;
  REQUIRE(learn_by_counting(seqs, o, m, &detail) == Status::kOk);
  for (std::size_t s2 = 0; s2 < 3; ++s2)
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(m.task_transition(i, s2, i) == Approx(11.0 / 12.0));
      CHECK(m.task_transition(i, s2, 1 - i) == Approx(1.0 / 12.0));
    }
  // The subtask tables are the same as with per-subtask switching.
  CHECK(m.subtask_transition(0, 1, 2) == Approx(1.5 / 3.5));
}

TEST_CASE("learn_by_counting: a fixed task switching rate is used as given") {
  const std::vector<TrainingSequence> seqs = {{0, {1, 2, 0}}, {0, {1, 0}}, {1, {2, 1, 0}}};
  TaskModel m = vocabulary();
  LearnOptions o;
  o.smoothing = Smoothing::kAddAlpha;
  o.task_switching = TaskSwitching::kFixed;
  o.switch_rate = 0.25;
  REQUIRE(learn_by_counting(seqs, o, m) == Status::kOk);
  CHECK(m.task_transition(0, 1, 0) == Approx(0.75));
  CHECK(m.task_transition(1, 2, 0) == Approx(0.25));
  o.switch_rate = 1.0;
  CHECK(learn_by_counting(seqs, o, m) == Status::kInvalidArgument);
}

TEST_CASE("Witten-Bell back-off: the CPT equals the hand computation") {
  // t0: (a x) (b x) nothing;  t0: (a x) nothing;  t1: (b x) (a x) nothing.
  const std::vector<TrainingSequence> seqs = {{0, {1, 2, 0}}, {0, {1, 0}}, {1, {2, 1, 0}}};
  TaskModel m = vocabulary();
  LearnOptions o;
  o.smoothing = Smoothing::kWittenBell;
  o.alpha = 0.3;         // the uniform share of G
  o.global_share = 0.5;  // g
  o.backoff_scale = 1.0;
  o.switch_rate = 0.01;
  o.restart_rate = 0.0;
  std::string detail;
  REQUIRE_MESSAGE(learn_by_counting(seqs, o, m, &detail) == Status::kOk, detail);
  // Row (t0, s = 1): n = 2 transitions to d = 2 distinct successors (2 and 0): lambda = 2 / (2 + 2).
  CHECK(witten_bell_lambda(2, 2, 1.0) == Approx(0.5));
  // Destinations over all tasks: nothing 3, (a x) 1, (b x) 1 of 5, so G = 0.7 n / 5 + 0.3 / 3.
  // u(. | t0) = 0.5 (t0's destinations: nothing 2, (b x) 1 of 3) + 0.5 G.
  const double u0 = 0.5 * 2.0 / 3.0 + 0.5 * 0.52, u1 = 0.5 * 0.24, u2 = 0.5 * 1.0 / 3.0 + 0.5 * 0.24;
  for (Storage storage : {Storage::kSparse, Storage::kDense}) {
    CAPTURE(to_string(storage));
    REQUIRE(convert_storage(m, storage) == Status::kOk);
    CHECK(m.subtask_transition(0, 1, 2) == Approx(0.5 * 0.5 + 0.5 * u2).epsilon(1e-6));
    CHECK(m.subtask_transition(0, 1, 0) == Approx(0.5 * 0.5 + 0.5 * u0).epsilon(1e-6));
    CHECK(m.subtask_transition(0, 1, 1) == Approx(0.5 * u1).epsilon(1e-6));
    // No counts from `nothing`: the row is u(. | t0) alone.
    CHECK(m.subtask_transition(0, 0, 0) == Approx(u0).epsilon(1e-6));
    CHECK(m.subtask_transition(0, 0, 1) == Approx(u1).epsilon(1e-6));
    // The task persists whatever the subtask, counted or not: 1 - sigma, sigma / (|T| - 1).
    for (std::size_t s2 = 0; s2 < 3; ++s2) {
      CHECK(m.task_transition(0, s2, 0) == Approx(0.99));
      CHECK(m.task_transition(0, s2, 1) == Approx(0.01));
    }
  }
}

TEST_CASE("deleted interpolation: more counts in a row, more weight on them") {
  // Task t0 always goes (a x) -> (b x): its lambda for well-counted rows comes out near 1.
  std::vector<TrainingSequence> seqs;
  for (int k = 0; k < 20; ++k) seqs.push_back({0, {1, 2, 0}});
  seqs.push_back({1, {2, 1, 0}});
  TaskModel m = vocabulary();
  LearnOptions o;
  o.smoothing = Smoothing::kDeletedInterpolation;
  REQUIRE(learn_by_counting(seqs, o, m) == Status::kOk);
  CHECK(m.subtask_transition(0, 1, 2) > 0.95);
}


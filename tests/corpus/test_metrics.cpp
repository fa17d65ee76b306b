#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "tools/corpus/corpus.hpp"
#include "tools/eval/eval.hpp"

using namespace taskrec;
using namespace taskrec::eval;

namespace {

corpus::Corpus read(const std::string& rows, const std::string& name) {
  std::istringstream in(std::string(corpus::kHeader) + "\n" + rows);
  return corpus::read_corpus(in, name);
}

// Training: t1 twice as `a b`, t2 once as `a c` (a = take x, b = take y, c = put z).
// Test: q1 (t1) `a b`, q2 (t2) `a c`, q3 (t1) `c`.
// With alpha -> 0 every model's numbers are fractions worked out by hand below.
const char* kTrain =
    "s1,t1,p1,take,x\ns1,t1,p1,take,y\n"
    "s2,t1,p2,take,x\ns2,t1,p2,take,y\n"
    "s3,t2,p3,take,x\ns3,t2,p3,put,z\n";
const char* kTest =
    "q1,t1,p4,take,x\nq1,t1,p4,take,y\n"
    "q2,t2,p5,take,x\nq2,t2,p5,put,z\n"
    "q3,t1,p6,put,z\n";

EvalResult run(const std::string& train, const std::string& test, std::vector<double> noise = {}) {
  Fold f;
  f.name = "hand";
  f.train = read(train, "train.csv");
  f.test = read(test, "test.csv");
  EvalOptions opt;
  opt.train.learn.alpha = 1e-9;
  opt.train.learn.smoothing = taskrec::dbn::Smoothing::kAddAlpha;  // the hand counts are add-alpha's
  opt.choose = false;
  opt.train.learn.object_confusion = opt.train.learn.action_confusion = 0.0;
  opt.noise = std::move(noise);
  std::ostringstream progress;
  return run_eval({f}, opt, progress);
}

const Metrics& of(const EvalResult& r, const std::string& name) {
  for (const ModelResult& m : r.models) {
    if (m.model == name) return m.metrics;
  }
  FAIL("no model " << name);
  return r.models.front().metrics;
}

struct Expected {
  double at1, at2, final_acc, correct, wrong, steps, top1, top3, log_loss;
};

void check(const Metrics& m, const Expected& e, const char* name) {
  INFO(name);
  constexpr double tol = 1e-6;
  CHECK(m.sequences == 3);
  CHECK(m.steps == 5);
  CHECK(m.accuracy_at(0) == doctest::Approx(e.at1).epsilon(tol));
  CHECK(m.accuracy_at(1) == doctest::Approx(e.at2).epsilon(tol));
  CHECK(m.at_count[1] == 2);            // two test sequences have 2 steps
  CHECK(m.at_count[2] == 0);            // none has 3
  CHECK(std::isnan(m.accuracy_at(2)));  // so acc@3 is undefined, not 0
  CHECK(m.accuracy_final() == doctest::Approx(e.final_acc).epsilon(tol));
  CHECK(m.share_correct() == doctest::Approx(e.correct).epsilon(tol));
  CHECK(m.share_wrong() == doctest::Approx(e.wrong).epsilon(tol));
  if (std::isnan(e.steps)) {
    CHECK(std::isnan(m.mean_steps_to_recognition()));
  } else {
    CHECK(m.mean_steps_to_recognition() == doctest::Approx(e.steps).epsilon(tol));
  }
  CHECK(m.next_count == 2);  // q1 step 1 and q2 step 1 have successors
  // The raw prediction, the end marker's mass included (no test step here is followed by the end).
  CHECK(m.next_top1_with_end() == doctest::Approx(e.top1).epsilon(tol));
  CHECK(m.next_top3_with_end() == doctest::Approx(e.top3).epsilon(tol));
  CHECK(m.next_log_loss_with_end() == doctest::Approx(e.log_loss).epsilon(1e-5));
}

}  // namespace

TEST_CASE("metrics: expected top-k credit under random tie breaking") {
  const std::vector<double> p = {0.4, 0.2, 0.2, 0.2, 0.0};
  CHECK(topk_credit(p, 0, 1) == 1.0);
  CHECK(topk_credit(p, 1, 1) == 0.0);
  CHECK(topk_credit(p, 1, 3) == doctest::Approx(2.0 / 3.0));  // 1 above, 3 tied for the 2 places left
  CHECK(topk_credit(p, 4, 3) == 0.0);
  CHECK(topk_credit(p, -1, 3) == 0.0);  // a truth the model cannot name
  const std::vector<double> uniform(4, 0.25);
  CHECK(topk_credit(uniform, 2, 1) == doctest::Approx(0.25));
}

TEST_CASE("metrics: a hand-computed corpus of three sequences, every model") {
  const EvalResult r = run(kTrain, kTest);
  CHECK(r.sequences == 3);
  CHECK(r.tasks == 2);
  CHECK(r.steps == 5);
  CHECK(r.unseen_test_steps == 0);
  // prior: tasks (2/3, 1/3) whatever is seen -> t1 always. Steps over the 9 training steps (with `nothing`):
  // a 3/9, nothing 3/9, b 2/9, c 1/9: after q1's a the truth b has two above it (top1 0, top3 1); after
  // q2's a the truth c has three above it.
  check(of(r, "prior"), {2.0 / 3, 1.0 / 2, 2.0 / 3, 2.0 / 3, 1.0 / 3, 1.0, 0.0, 0.5,
                         (-std::log(2.0 / 9) - std::log(1.0 / 9)) / 2},
        "prior");
  // bag: P(s | t1) = a, b, nothing 1/3 each; P(s | t2) = a, c, nothing 1/3 each.
  //  q1: after a (2/3, 1/3) right, recognised at 1; next a 1/3, nothing 1/3, b 2/9, c 1/9; after b t1.
  //  q2: after a t1 (wrong, recognised wrong at 1); next c 1/9 (3 above); after c t2 (right).
  //  q3: c -> t2 (wrong), recognised wrong.
  check(of(r, "bag"), {1.0 / 3, 1.0, 2.0 / 3, 1.0 / 3, 2.0 / 3, 1.0, 0.0, 0.5,
                       (-std::log(2.0 / 9) - std::log(1.0 / 9)) / 2},
        "bag");
  // bigram: both tasks start with a; t1: a -> b, t2: a -> c.
  //  q1: after a (2/3, 1/3) right, recognised; next b 2/3, c 1/3 (top1); after b t1.
  //  q2: after a wrong, recognised wrong; next c 1/3 (second: top3 only); after c t2.
  //  q3: c first is unseen for both: P(c | t1) = a/(2 + 4a) * 2/3 vs a/(1 + 4a) * 1/3, t1 ahead by a
  //  hair (right, credit 1) but near 1/2, so never recognised.
  const Expected chain{2.0 / 3, 1.0, 1.0, 1.0 / 3, 1.0 / 3, 1.0, 0.5, 1.0, (-std::log(2.0 / 3) - std::log(1.0 / 3)) / 2};
  check(of(r, "bigram"), chain, "bigram");
  // The DBN with no observation confusion sees the same evidence as bigram and, on these data, makes the
  // same decisions and predictions: after q2's c, t1's path switches task (uniformly) at no gain.
  check(of(r, "dbn_exact"), chain, "dbn_exact");
  check(of(r, "dbn_bk"), chain, "dbn_bk");
}

TEST_CASE("metrics: an unseen step, an empty sequence and a one-step sequence do not break any model") {
  const EvalResult r = run(kTrain,
                           "u1,t1,p4,take,x\nu1,t1,p4,take,w\nu1,t1,p4,wash,y\nu1,t1,p4,take,y\n"  // unseen pair, unseen label
                           "u2,t2,p5,none,none\n"                                                  // empty
                           "u3,t2,p6,take,x\n"                                                     // one step
                           "u4,t9,p7,take,x\n",                                                    // unseen task
                           {0.0, 0.3});
  CHECK(r.sequences == 4);
  CHECK(r.steps == 6);
  CHECK(r.unseen_test_steps == 2);  // (take, w) and (wash, y)
  CHECK(r.unseen_test_tasks == 1);
  for (const ModelResult& mr : r.models) {
    INFO(mr.model);
    const Metrics& m = mr.metrics;
    CHECK(m.empty == 1);
    CHECK(m.final_count == 3);          // the empty sequence is in no accuracy
    CHECK(m.at_count[0] == 3);
    CHECK(m.at_count[1] == 1);
    CHECK(m.next_count == 3);           // only u1 has successors
    CHECK(m.next_unseen == 2);          // two of its successors are unseen: a miss for every model
    CHECK(m.next_top3() <= 1.0 / 3 + 1e-12);
    CHECK(std::isfinite(m.next_log_loss()));
    CHECK(std::isfinite(m.accuracy_final()));
    // u4's task is not in training: never right.
    CHECK(m.final_sum <= 2.0 + 1e-12);
  }
  REQUIRE(r.noise.size() == 2);
  for (const NoiseResult& n : r.noise) {
    for (const ModelResult& mr : n.models) CHECK(std::isfinite(mr.metrics.accuracy_final()));
  }
}

TEST_CASE("metrics: noise 0 reproduces the clean run, and noise draws are reproducible") {
  const EvalResult r = run(kTrain, kTest, {0.0, 0.4});
  REQUIRE(r.noise.size() == 2);
  CHECK(r.noise[0].models[0].metrics.accuracy_final() == of(r, "dbn_exact").accuracy_final());
  CHECK(r.noise[0].models[0].metrics.next_log_loss() == of(r, "dbn_exact").next_log_loss());
  const EvalResult again = run(kTrain, kTest, {0.0, 0.4});
  CHECK(again.noise[1].models[0].metrics.log_loss == r.noise[1].models[0].metrics.log_loss);
}

TEST_CASE("noise: the share of replaced labels is the rate, and a replacement is always a different label") {
  std::string rows;
  for (int k = 0; k < 400; ++k) rows.append("n").append(std::to_string(k)).append(",t1,p,take,x\n");
  const corpus::Corpus test = read(rows, "n.csv");
  const corpus::Corpus train = read(kTrain, "train.csv");
  const io::ModelConfig cfg = corpus::train_model(train, {});
  const corpus::Vocabulary v(cfg.model);
  const auto noisy = make_test_set(test, cfg, 0.3, 7);
  double changed_action = 0, changed_object = 0;
  for (const TestSequence& t : noisy) {
    changed_action += t.observed[0].action != v.action("take");
    changed_object += t.observed[0].object != v.object("x");
    CHECK(t.truth[0] == v.subtask(corpus::Step{"take", "x"}));
  }
  // 400 draws at 0.3: the standard deviation of the share is 0.023; 4 sigma either side.
  CHECK(changed_action / 400 == doctest::Approx(0.3).epsilon(0.31));
  CHECK(changed_object / 400 == doctest::Approx(0.3).epsilon(0.31));
}

TEST_CASE("folds: groups never split, sizes balanced, every sequence tested once") {
  std::string rows;
  for (int k = 0; k < 12; ++k) {
    rows.append("s").append(std::to_string(k)).append(",t").append(std::to_string(k % 2)).append(",g");
    rows.append(std::to_string(k % 5)).append(",take,x\n");
  }
  const corpus::Corpus c = read(rows, "f.csv");
  const auto folds = folds_by_group(c, 3, false);
  REQUIRE(folds.size() == 3);
  std::set<std::string> tested;
  for (const Fold& f : folds) {
    std::set<std::string> train_groups;
    for (const auto& s : f.train.sequences) train_groups.insert(s.group);
    for (const auto& s : f.test.sequences) {
      CHECK(train_groups.count(s.group) == 0);
      CHECK(tested.insert(s.id).second);
    }
    CHECK(f.train.sequences.size() + f.test.sequences.size() == 12);
    CHECK(f.test.sequences.size() >= 3);
    CHECK(f.test.sequences.size() <= 5);
  }
  CHECK(tested.size() == 12);
  CHECK_THROWS_AS(folds_by_group(c, 6, false), corpus::CorpusError);  // 5 groups
  CHECK(folds_by_group(c, 6, true).size() == 6);
}

TEST_CASE("a fixed task switching rate replaces every learned task transition, and the model still validates") {
  const corpus::Corpus train = read(kTrain, "train.csv");
  corpus::TrainSettings counted;
  counted.learn.smoothing = dbn::Smoothing::kAddAlpha;  // the paper's per-subtask task transitions
  const io::ModelConfig cfg = corpus::train_model(train, counted);
  corpus::TrainSettings fixed = counted;
  fixed.learn.task_switching = dbn::TaskSwitching::kFixed;
  fixed.learn.switch_rate = 0.02;
  const io::ModelConfig sw = corpus::train_model(train, fixed);
  const auto& m = sw.model;
  CHECK(m.validate() == Status::kOk);
  for (std::size_t s2 = 0; s2 < m.subtasks(); ++s2) {
    for (std::size_t i = 0; i < m.tasks(); ++i) {
      for (std::size_t j = 0; j < m.tasks(); ++j) {
        CHECK(m.task_transition(i, s2, j) == doctest::Approx(i == j ? 0.98 : 0.02 / (m.tasks() - 1)));
      }
    }
  }
  // Learned by counting, a task that never showed the step is redrawn uniformly (what the switch replaces):
  // t2 never showed `take y` (subtask 2).
  const long take_y = corpus::Vocabulary(cfg.model).subtask(corpus::Step{"take", "y"});
  CHECK(cfg.model.task_transition(1, static_cast<std::size_t>(take_y), 0) == doctest::Approx(0.5));
  // Everything else is the learned model's.
  CHECK(m.subtask_transition(0, 1, 2) == cfg.model.subtask_transition(0, 1, 2));
}

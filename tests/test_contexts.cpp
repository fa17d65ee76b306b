// The second-order subtask chain (algo/dbn/contexts.hpp, context_filter.hpp): its tables against
// hand-computed Witten-Bell, its filter against enumeration of every path of the unrolled network.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>

#include "algo/dbn/context_filter.hpp"
#include "algo/dbn/filter.hpp"
#include "algo/dbn/learn.hpp"
#include "tests/brute_force.hpp"

using namespace taskrec;
using namespace taskrec::dbn;

namespace {

// Vocabulary of S subtasks over the labels x, y and a, b; subtask 0 is `nothing`.
TaskModel vocabulary(std::size_t tasks, std::size_t subtasks) {
  TaskModel m;
  m.object_names = {"none", "x", "y"};
  m.action_names = {"none", "a", "b"};
  m.subtask_action = {0, 1, 1, 2, 2};
  m.subtask_object = {0, 1, 2, 1, 2};
  m.subtask_action.resize(subtasks);
  m.subtask_object.resize(subtasks);
  m.nothing = 0;
  for (std::size_t i = 0; i < tasks; ++i) m.task_names.push_back(std::string("t").append(std::to_string(i)));
  return m;
}

// An order-2 model learned from random sequences (with the restart and the background task when asked).
TaskModel order2_model(std::uint64_t seed, bool restart_and_unknown) {
  std::mt19937_64 rng(seed);
  const std::size_t S = std::uniform_int_distribution<std::size_t>(4, 5)(rng);
  const std::size_t T = std::uniform_int_distribution<std::size_t>(2, 3)(rng);
  TaskModel m = vocabulary(T, S);
  std::vector<TrainingSequence> seqs;
  for (int k = 0; k < 10; ++k) {
    TrainingSequence q;
    q.task = std::uniform_int_distribution<std::size_t>(0, T - 1)(rng);
    const std::size_t n = std::uniform_int_distribution<std::size_t>(2, 5)(rng);
    for (std::size_t t = 0; t < n; ++t) {
      q.subtasks.push_back(std::uniform_int_distribution<std::uint32_t>(1, static_cast<std::uint32_t>(S - 1))(rng));
    }
    q.subtasks.push_back(0);
    seqs.push_back(q);
  }
  LearnOptions o;
  o.order = 2;
  o.context_scale = 0.7;
  o.global_share = 0.2;
  o.alpha = 0.05;
  o.switch_rate = 0.05;
  o.restart_rate = restart_and_unknown ? 0.1 : 0.0;
  o.unknown_prior = restart_and_unknown ? 0.1 : 0.0;
  o.object_confusion = o.action_confusion = 0.2;
  std::string detail;
  REQUIRE_MESSAGE(learn_by_counting(seqs, o, m, &detail) == Status::kOk, detail);
  REQUIRE(m.contexts.pairs() > 0);
  return m;
}

std::vector<Evidence> random_evidence(const TaskModel& m, std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Evidence> out(n);
  for (auto& e : out) {
    e.reset(m.objects(), m.actions());
    for (std::size_t o = 0; o < m.objects(); ++o) e.object[o] = u(rng);
    for (std::size_t a = 0; a < m.actions(); ++a) e.action[a] = u(rng);
  }
  return out;
}

// Every path (T_1..T_n, S_1..S_n, restart or not at each step) of the unrolled order-2 network, its
// probability from the reference accessors and the subtask history itself: the context of a step is the
// pair (previous subtask, or `start` at the beginning and after a restart; current subtask) when the
// model lists it, else the current subtask alone. Returns p(T_n, S_n, e_1..n) [s * T + i] and p(e_1..n).
struct Enumerated {
  std::vector<long double> joint;
  long double evidence = 0.0;
};
Enumerated enumerate_histories(const TaskModel& m, const std::vector<Evidence>& evidence) {
  const std::size_t T = m.tasks(), S = m.subtasks(), n = evidence.size();
  Enumerated out;
  out.joint.assign(S * T, 0.0);
  auto context = [&](std::size_t previous, std::size_t current) {
    const long pair = find_pair_context(m, previous, current);
    return pair >= 0 ? static_cast<std::size_t>(pair) : current;
  };
  std::function<void(std::size_t, std::size_t, std::size_t, std::size_t, long double)> walk =
      [&](std::size_t t, std::size_t task, std::size_t previous, std::size_t current, long double p) {
        if (t == n) {
          out.joint[current * T + task] += p;
          out.evidence += p;
          return;
        }
        const std::size_t c = context(previous, current);
        for (std::size_t j = 0; j < T; ++j)
          for (std::size_t s = 0; s < S; ++s) {
            const long double l = testing::evidence_likelihood(m, evidence[t], s);
            const long double go = (1.0L - m.restart) * context_transition(m, task, c, s) * m.task_transition(task, s, j);
            if (go > 0) walk(t + 1, j, current, s, p * go * l);
            const long double restart = m.restart * m.restart_target(task, j) * m.subtask_init[s * T + j];
            if (restart > 0) walk(t + 1, j, S, s, p * restart * l);
          }
      };
  for (std::size_t i = 0; i < T; ++i)
    for (std::size_t s = 0; s < S; ++s) walk(1, i, S, s, m.initial(i, s) * testing::evidence_likelihood(m, evidence[0], s));
  return out;
}

}  // namespace

TEST_CASE("contexts: lambda2 and the order-2 CPT match a hand-computed Witten-Bell case") {
  // Subtasks 0 nothing, 1 "a x", 2 "a y", 3 "b x". Task t0: [1 2 3 0] and [1 2 1 0]; task t1: [2 1 0].
  TaskModel m = vocabulary(2, 4);
  const std::vector<TrainingSequence> seqs = {{0, {1, 2, 3, 0}}, {0, {1, 2, 1, 0}}, {1, {2, 1, 0}}};
  LearnOptions o;
  o.order = 2;
  o.context_scale = 0.5;
  std::string detail;
  REQUIRE_MESSAGE(learn_by_counting(seqs, o, m, &detail) == Status::kOk, detail);
  // Pairs followed by a step: (start, 1) (1, 2) (2, 3) (2, 1) (start, 2).
  CHECK(m.contexts.pairs() == 5);
  const long c12 = find_pair_context(m, 1, 2);
  REQUIRE(c12 >= 4);
  CHECK(context_sub(m, static_cast<std::size_t>(c12)) == 2);
  // (1, 2) in t0: n = 2 transitions to d = 2 distinct successors (3 and 1), lambda2 = 2 / (2 + 0.5 * 2).
  const double lambda2 = 2.0 / 3.0;
  const std::size_t k = static_cast<std::size_t>(c12) - 4;
  CHECK(m.contexts.keep[k * 2 + 0] == doctest::Approx(1.0 - lambda2).epsilon(1e-15));
  CHECK(m.contexts.keep[k * 2 + 1] == 1.0);  // t1 never showed (1, 2): order 1 exactly
  for (std::size_t s2 = 0; s2 < 4; ++s2) {
    const double counted = s2 == 3 || s2 == 1 ? 0.5 : 0.0;
    const double want = lambda2 * counted + (1.0 - lambda2) * m.subtask_transition(0, 2, s2);
    CHECK(context_transition(m, 0, static_cast<std::size_t>(c12), s2) == doctest::Approx(want).epsilon(1e-15));
    CHECK(context_transition(m, 1, static_cast<std::size_t>(c12), s2) == m.subtask_transition(1, 2, s2));
  }
  // The routing: after "a x > a y" comes "b x": the pair (2, 3) is a context; (2, 2) is not.
  CHECK(next_context(m, static_cast<std::size_t>(c12), 3) == static_cast<std::size_t>(find_pair_context(m, 2, 3)));
  CHECK(next_context(m, static_cast<std::size_t>(c12), 2) == 2);
  CHECK(initial_context(m, 1) == static_cast<std::size_t>(find_pair_context(m, 4, 1)));
  CHECK(initial_context(m, 3) == 3);
  CHECK(context_name(m, static_cast<std::size_t>(find_pair_context(m, 4, 1))) == "start > a x");
  // Order 1 learns no contexts and the same order-1 tables.
  TaskModel first = vocabulary(2, 4);
  o.order = 1;
  REQUIRE(learn_by_counting(seqs, o, first, &detail) == Status::kOk);
  CHECK(first.contexts.empty());
  CHECK(first.subtask_background == m.subtask_background);
  CHECK(first.subtask_init == m.subtask_init);
}

TEST_CASE("contexts: the order-2 CPT is normalised for every (context, task), and validate() catches a broken row") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    TaskModel m = order2_model(seed, true);
    for (std::size_t c = 0; c < context_count(m); ++c)
      for (std::size_t i = 0; i < m.tasks(); ++i) {
        double sum = 0.0;
        for (std::size_t s2 = 0; s2 < m.subtasks(); ++s2) {
          const double p = context_transition(m, i, c, s2);
          CHECK(p >= 0.0);
          sum += p;
        }
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
      }
    m.contexts.listed_value[0] += 0.01;
    std::string detail;
    CHECK(m.validate(&detail) == Status::kNotNormalised);
    CHECK(detail.find("contexts: P(S | ") == 0);
  }
}

TEST_CASE("context filter equals enumeration over subtask histories to 1e-12: restart, unknown task, dense and sparse, inside TaskFilter too") {
  constexpr std::size_t kSlices = 3;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    const TaskModel sparse = order2_model(seed, seed != 3);
    TaskModel dense = sparse;
    REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
    std::mt19937_64 rng(seed * 31);
    const auto evidence = random_evidence(sparse, kSlices, rng);
    for (const TaskModel* m : {&sparse, static_cast<const TaskModel*>(&dense)}) {
      CAPTURE(to_string(m->storage));
      ContextFilter f(*m);
      TaskFilter outer(*m, Engine::kExact);  // steps the same ContextFilter inside
      REQUIRE(outer.uses_contexts());
      const std::size_t T = m->tasks(), S = m->subtasks();
      for (std::size_t t = 1; t <= kSlices; ++t) {
        REQUIRE(f.update(evidence[t - 1]).status == Status::kOk);
        REQUIRE(outer.update(evidence[t - 1]).status == Status::kOk);
        const auto bf = enumerate_histories(*m, {evidence.begin(), evidence.begin() + static_cast<long>(t)});
        double worst = 0.0;
        for (std::size_t k = 0; k < S * T; ++k) {
          worst = std::max(worst, std::fabs(outer.belief()[k] - static_cast<double>(bf.joint[k] / bf.evidence)));
        }
        CHECK(outer.log_likelihood() == f.log_likelihood());
        for (std::size_t i = 0; i < T; ++i) {
          long double task = 0.0;
          for (std::size_t s = 0; s < S; ++s) task += bf.joint[s * T + i];
          worst = std::max(worst, std::fabs(f.task_belief()[i] - static_cast<double>(task / bf.evidence)));
        }
        for (std::size_t s = 0; s < S; ++s) {
          long double sub = 0.0;
          for (std::size_t i = 0; i < T; ++i) sub += bf.joint[s * T + i];
          worst = std::max(worst, std::fabs(f.subtask_belief()[s] - static_cast<double>(sub / bf.evidence)));
        }
        CHECK(worst <= 1e-12);
        CHECK(f.log_likelihood() == doctest::Approx(static_cast<double>(std::log(bf.evidence))).epsilon(1e-12));
      }
      // The one-step prediction against the enumeration with a slice of no evidence (uniform vectors).
      Evidence none;
      none.reset(m->objects(), m->actions());
      none.set_object(-1);
      none.set_action(-1);
      std::vector<Evidence> ahead(evidence.begin(), evidence.end());
      ahead.push_back(none);
      const auto bf = enumerate_histories(*m, ahead);
      for (std::size_t s = 0; s < S; ++s) {
        long double sub = 0.0;
        for (std::size_t i = 0; i < T; ++i) sub += bf.joint[s * T + i];
        CHECK(f.predicted_subtasks()[s] == doctest::Approx(static_cast<double>(sub / bf.evidence)).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("context filter without pair contexts equals TaskFilter to 1e-12") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    TaskModel m = order2_model(seed, true);
    m.contexts = SubtaskContexts{};
    REQUIRE(m.validate() == Status::kOk);
    ContextFilter c(m);
    FilterOptions factored;
    factored.joint_table = false;
    TaskFilter f(m, Engine::kExact, factored);
    REQUIRE_FALSE(f.uses_contexts());
    std::mt19937_64 rng(seed);
    for (const Evidence& e : random_evidence(m, 12, rng)) {
      REQUIRE(c.update(e).status == Status::kOk);
      REQUIRE(f.update(e).status == Status::kOk);
      for (std::size_t i = 0; i < m.tasks(); ++i) {
        CHECK(c.task_belief()[i] == doctest::Approx(f.task_belief()[i]).epsilon(1e-12));
        CHECK(c.predicted_tasks()[i] == doctest::Approx(f.predicted_tasks()[i]).epsilon(1e-12));
      }
      for (std::size_t s = 0; s < m.subtasks(); ++s) {
        CHECK(c.predicted_subtasks()[s] == doctest::Approx(f.predicted_subtasks()[s]).epsilon(1e-12));
      }
      CHECK(c.log_likelihood() == doctest::Approx(f.log_likelihood()).epsilon(1e-12));
    }
  }
}

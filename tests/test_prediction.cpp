// Prediction beyond one slice: n-step marginals and the most probable remaining sequence against brute
// force, the expected steps to completion against a hand computation and brute force.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>

#include "algo/dbn/filter.hpp"
#include "algo/dbn/predictor.hpp"
#include "tests/brute_force.hpp"
#include "tests/support/synthetic_model.hpp"

using namespace taskrec;
using namespace taskrec::dbn;

namespace {

testing::SyntheticSpec spec_of(std::size_t tasks, std::size_t subtasks, std::uint64_t seed) {
  testing::SyntheticSpec s;
  s.tasks = tasks;
  s.subtasks = subtasks;
  s.successors = 2;
  s.background = 0.1;
  s.task_switch = 0.1;
  s.confusion = 0.2;
  s.seed = seed;
  return s;
}

std::vector<Evidence> hard_evidence(const TaskModel& m, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Evidence> out(n);
  for (auto& e : out) {
    const std::size_t s = std::uniform_int_distribution<std::size_t>(1, m.subtasks() - 1)(rng);
    e.reset(m.objects(), m.actions());
    e.set_object(m.subtask_object[s]);
    e.set_action(m.subtask_action[s]);
  }
  return out;
}

// A one-task dense model built by hand: subtasks nothing = 0, a = 1, b = 2, rows given.
TaskModel chain(const double (&rows)[3][3]) {
  TaskModel m;
  m.task_names = {"t"};
  m.object_names = {"none", "x"};
  m.action_names = {"none", "a", "b"};
  m.subtask_action = {0, 1, 2};
  m.subtask_object = {0, 1, 1};
  m.nothing = 0;
  m.task_prior = {1.0};
  m.subtask_init = {0.0, 1.0, 0.0};
  m.storage = Storage::kDense;
  m.subtask_dense.assign(9, 0.0);
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t s2 = 0; s2 < 3; ++s2) m.subtask_dense[s2 * 3 + s] = rows[s][s2];  // [(s2 * |S| + s) * |T|]
  m.task_dense.assign(3, 1.0);
  m.object_channel = LabelChannel{2, 0.0, {}};
  m.action_channel = LabelChannel{3, 0.0, {}};
  REQUIRE(m.validate() == Status::kOk);
  return m;
}

}  // namespace

TEST_CASE("n-step marginals equal enumeration of the unobserved future slices") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TaskModel m = testing::make_synthetic_model(spec_of(2 + seed % 2, 5, seed));
    const auto evidence = hard_evidence(m, 2, seed);
    TaskFilter f(m, Engine::kExact);
    for (const auto& e : evidence) f.update(e);
    constexpr std::size_t kSteps = 3;
    Predictor p(m, kSteps);
    std::vector<double> sub(kSteps * m.subtasks()), task(kSteps * m.tasks());
    REQUIRE(p.marginals(f.belief(), kSteps, sub, task) == Status::kOk);
    for (std::size_t n = 1; n <= kSteps; ++n) {
      std::vector<Evidence> ev = evidence;
      std::vector<bool> observed(evidence.size(), true);
      for (std::size_t k = 0; k < n; ++k) {
        ev.push_back(evidence.back());
        observed.push_back(false);
      }
      const auto bf = testing::enumerate(m, ev, observed);
      for (std::size_t s = 0; s < m.subtasks(); ++s) {
        double q = 0.0;
        for (std::size_t i = 0; i < m.tasks(); ++i) q += bf.normalised(s * m.tasks() + i);
        CHECK(std::fabs(sub[(n - 1) * m.subtasks() + s] - q) <= 1e-12);
      }
      for (std::size_t i = 0; i < m.tasks(); ++i) {
        double q = 0.0;
        for (std::size_t s = 0; s < m.subtasks(); ++s) q += bf.normalised(s * m.tasks() + i);
        CHECK(std::fabs(task[(n - 1) * m.tasks() + i] - q) <= 1e-12);
      }
    }
    // The first n-step marginal is the filter's own one-step prediction.
    for (std::size_t s = 0; s < m.subtasks(); ++s) CHECK(sub[s] == doctest::Approx(f.predicted_subtasks()[s]).epsilon(1e-13));
  }
}

TEST_CASE("the most probable remaining sequence is the best path found by enumeration") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    TaskModel m = testing::make_synthetic_model(spec_of(2, 5, seed + 10));
    if (seed % 2 == 0) REQUIRE(convert_storage(m, Storage::kDense) == Status::kOk);
    const auto evidence = hard_evidence(m, 2, seed);
    TaskFilter f(m, Engine::kExact);
    for (const auto& e : evidence) f.update(e);
    constexpr std::size_t kHorizon = 4;
    Predictor p(m, kHorizon);
    RemainingSequence rest;
    REQUIRE(p.remaining(f.belief(), rest) == Status::kOk);
    // Enumerate every future path (i_k, s_k), k = 1..K <= horizon, whose first `nothing` is at K.
    const std::size_t T = m.tasks(), S = m.subtasks();
    double best = -1.0;
    std::vector<std::size_t> best_path, path;
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i) {
        const double p0 = f.belief()[s * T + i];
        if (s == m.nothing) {
          if (p0 > best) {
            best = p0;
            best_path.clear();
          }
          continue;
        }
        std::function<void(std::size_t, std::size_t, double)> walk = [&](std::size_t ps, std::size_t pi, double q) {
          if (path.size() == kHorizon) return;
          for (std::size_t s2 = 0; s2 < S; ++s2)
            for (std::size_t j = 0; j < T; ++j) {
              const double q2 = q * m.subtask_transition(pi, ps, s2) * m.task_transition(pi, s2, j);
              path.push_back(s2);
              if (s2 == m.nothing) {
                if (q2 > best) {
                  best = q2;
                  best_path.assign(path.begin(), path.end() - 1);
                }
              } else {
                walk(s2, j, q2);
              }
              path.pop_back();
            }
        };
        walk(s, i, p0);
      }
    CHECK(rest.reached_nothing);
    CHECK(rest.probability == doctest::Approx(best).epsilon(1e-12));
    REQUIRE(rest.length == best_path.size());
    for (std::size_t k = 0; k < rest.length; ++k) CHECK(rest.subtask[k] == best_path[k]);
  }
}

TEST_CASE("expected steps to completion: a hand-computed chain and brute force") {
  SUBCASE("a -> b -> nothing: one step remains after a, none after b") {
    const double rows[3][3] = {{0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}};
    const TaskModel m = chain(rows);
    Predictor p(m, 8);
    const std::vector<double> at_a = {0.0, 1.0, 0.0}, at_b = {0.0, 0.0, 1.0}, done = {1.0, 0.0, 0.0};
    CHECK(p.completion(at_a).expected_steps == doctest::Approx(1.0));
    CHECK(p.completion(at_b).expected_steps == doctest::Approx(0.0));
    CHECK(p.completion(done).expected_steps == doctest::Approx(0.0));
    RemainingSequence rest;
    REQUIRE(p.remaining(at_a, rest) == Status::kOk);
    REQUIRE(rest.length == 1);
    CHECK(rest.subtask[0] == 2);
    CHECK(rest.probability == doctest::Approx(1.0));
  }
  SUBCASE("a repeats with probability 1/2: sum_k (k-1) 2^-k = 1, tail 2^-H") {
    const double rows[3][3] = {{0.0, 1.0, 0.0}, {0.5, 0.5, 0.0}, {1.0, 0.0, 0.0}};
    const TaskModel m = chain(rows);
    Predictor p(m, 8);
    const Completion c = p.completion(std::vector<double>{0.0, 1.0, 0.0}, 30);
    CHECK(c.expected_steps == doctest::Approx(1.0 - 31.0 / std::pow(2.0, 30)).epsilon(1e-12));
    CHECK(c.tail == doctest::Approx(std::pow(2.0, -30)));
  }
  SUBCASE("random model: the truncated expectation equals the sum over enumerated paths") {
    const TaskModel m = testing::make_synthetic_model(spec_of(2, 4, 3));
    TaskFilter f(m, Engine::kExact);
    for (const auto& e : hard_evidence(m, 2, 3)) f.update(e);
    constexpr std::size_t kH = 5;
    Predictor p(m, 4);
    const Completion c = p.completion(f.belief(), kH);
    const std::size_t T = m.tasks(), S = m.subtasks();
    double expected = 0.0, tail = 0.0;
    std::function<void(std::size_t, std::size_t, std::size_t, double)> walk = [&](std::size_t s, std::size_t i,
                                                                                   std::size_t k, double q) {
      if (k == kH) {
        tail += q;
        return;
      }
      for (std::size_t s2 = 0; s2 < S; ++s2)
        for (std::size_t j = 0; j < T; ++j) {
          const double q2 = q * m.subtask_transition(i, s, s2) * m.task_transition(i, s2, j);
          if (s2 == m.nothing) {
            expected += q2 * static_cast<double>(k);  // first `nothing` at step k+1: k subtasks before it
          } else {
            walk(s2, j, k + 1, q2);
          }
        }
    };
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i)
        if (s != m.nothing) walk(s, i, 0, f.belief()[s * T + i]);
    CHECK(c.expected_steps == doctest::Approx(expected).epsilon(1e-12));
    CHECK(c.tail == doctest::Approx(tail).epsilon(1e-12));
  }
}

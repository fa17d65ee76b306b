// The filters against brute-force enumeration of the unrolled network, on random models.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include "algo/capacity.hpp"
#include "algo/dbn/filter.hpp"
#include "algo/dbn/transition.hpp"
#include "firmware_like/io/model_config.hpp"
#include "tests/brute_force.hpp"
#include "tests/support/synthetic_model.hpp"

using namespace taskrec;
using namespace taskrec::dbn;

namespace {

// Random soft evidence: a Dirichlet-like vector on each channel, sometimes hard, sometimes unknown.
std::vector<Evidence> random_evidence(const TaskModel& m, std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Evidence> out(n);
  for (auto& e : out) {
    e.reset(m.objects(), m.actions());
    const double kind = u(rng);
    if (kind < 0.2) {
      e.set_object(std::uniform_int_distribution<long>(0, static_cast<long>(m.objects()) - 1)(rng));
      e.set_action(-1);
    } else {
      for (std::size_t o = 0; o < m.objects(); ++o) e.object[o] = u(rng);
      for (std::size_t a = 0; a < m.actions(); ++a) e.action[a] = u(rng) * 3.0;  // any scale
    }
  }
  return out;
}

// The filter's options with the joint-table step on (the default for small models) or off.
FilterOptions step_options(bool joint_table) {
  FilterOptions o;
  o.joint_table = joint_table;
  return o;
}

testing::SyntheticSpec small_spec(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  testing::SyntheticSpec spec;
  spec.tasks = std::uniform_int_distribution<std::size_t>(2, 3)(rng);
  spec.subtasks = std::uniform_int_distribution<std::size_t>(4, 6)(rng);
  spec.successors = std::uniform_int_distribution<std::size_t>(1, 3)(rng);
  spec.background = 0.1;
  spec.task_switch = 0.1;
  spec.confusion = 0.2;
  spec.seed = seed;
  return spec;
}

// A small model learned with the back-off (Witten-Bell, a global share, a restart and the background
// task `unknown`) from random training sequences: 2 or 3 tasks, 4 or 5 subtasks.
TaskModel backoff_model(std::uint64_t seed, Smoothing smoothing = Smoothing::kWittenBell) {
  std::mt19937_64 rng(seed);
  TaskModel m;
  m.object_names = {"none", "x", "y"};
  m.action_names = {"none", "a", "b"};
  m.subtask_action = {0, 1, 1, 2, 2};
  m.subtask_object = {0, 1, 2, 1, 2};
  const std::size_t S = std::uniform_int_distribution<std::size_t>(4, 5)(rng);
  m.subtask_action.resize(S);
  m.subtask_object.resize(S);
  m.nothing = 0;
  const std::size_t T = std::uniform_int_distribution<std::size_t>(2, 3)(rng);
  for (std::size_t i = 0; i < T; ++i) m.task_names.push_back(std::string("t").append(std::to_string(i)));
  std::vector<TrainingSequence> seqs;
  for (int k = 0; k < 8; ++k) {
    TrainingSequence q;
    q.task = std::uniform_int_distribution<std::size_t>(0, T - 1)(rng);
    const std::size_t n = std::uniform_int_distribution<std::size_t>(1, 4)(rng);
    for (std::size_t t = 0; t < n; ++t) q.subtasks.push_back(std::uniform_int_distribution<std::uint32_t>(1, static_cast<std::uint32_t>(S - 1))(rng));
    q.subtasks.push_back(0);
    seqs.push_back(q);
  }
  LearnOptions o;
  o.smoothing = smoothing;
  o.global_share = 0.2;
  o.alpha = 0.05;
  o.switch_rate = 0.05;
  o.restart_rate = 0.1;
  o.unknown_prior = 0.1;
  o.object_confusion = o.action_confusion = 0.2;
  std::string detail;
  REQUIRE_MESSAGE(learn_by_counting(seqs, o, m, &detail) == Status::kOk, detail);
  return m;
}

// The models the kernel tests run on, sparse: four small random ones, three whose |T| exercises every block
// of the gather (21 = 16 + 4 + 1; 48 = three blocks of 16 doubles, or 32 + 16 floats; 64 = four blocks of 16
// doubles, two of 32 floats), and the paper's.
std::vector<TaskModel> kernel_models() {
  std::vector<TaskModel> models;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) models.push_back(testing::make_synthetic_model(small_spec(seed)));
  for (std::size_t tasks : {21, 48, 64}) {
    testing::SyntheticSpec spec;
    spec.tasks = tasks;
    spec.subtasks = 9;
    spec.successors = 3;
    spec.seed = tasks;
    models.push_back(testing::make_synthetic_model(spec));
  }
  io::ModelConfig paper;
  std::string error;
  REQUIRE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", paper, error));
  models.push_back(paper.model);
  // The back-off shape, the restart and the background task in the kernels.
  models.push_back(backoff_model(11));
  return models;
}

}  // namespace

TEST_CASE("exact filter with back-off, restart and the unknown task equals enumeration to 1e-12, dense and sparse") {
  constexpr std::size_t kSlices = 4;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    const TaskModel sparse = backoff_model(seed, seed % 2 ? Smoothing::kWittenBell : Smoothing::kDeletedInterpolation);
    REQUIRE(!sparse.subtask_backoff.empty());
    REQUIRE(sparse.unknown >= 0);
    TaskModel dense = sparse;
    REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
    std::mt19937_64 rng(seed * 17);
    const auto evidence = random_evidence(sparse, kSlices, rng);
    for (const TaskModel* m : {&sparse, static_cast<const TaskModel*>(&dense)}) {
      CAPTURE(to_string(m->storage));
      // Both steps against one enumeration: the joint table's and the factored one.
      TaskFilter filters[] = {TaskFilter(*m, Engine::kExact, step_options(true)),
                              TaskFilter(*m, Engine::kExact, step_options(false))};
      REQUIRE(filters[0].uses_joint_table());
      REQUIRE_FALSE(filters[1].uses_joint_table());
      const std::size_t T = m->tasks(), S = m->subtasks();
      for (std::size_t t = 1; t <= kSlices; ++t) {
        std::vector<Evidence> prefix(evidence.begin(), evidence.begin() + static_cast<long>(t));
        const auto bf = testing::enumerate(*m, prefix, std::vector<bool>(t, true));
        for (TaskFilter& f : filters) {
          CAPTURE(f.uses_joint_table());
          REQUIRE(f.update(evidence[t - 1]).status == Status::kOk);
          double worst = 0.0;
          for (std::size_t k = 0; k < S * T; ++k) worst = std::max(worst, std::fabs(f.belief()[k] - bf.normalised(k)));
          CHECK(worst <= 1e-12);
          CHECK(f.log_likelihood() == doctest::Approx(static_cast<double>(std::log(bf.evidence))).epsilon(1e-12));
        }
      }
    }
  }
}

TEST_CASE("exact filter equals enumeration of the unrolled network to 1e-12, dense and sparse") {
  constexpr std::size_t kSlices = 5;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    const TaskModel sparse = testing::make_synthetic_model(small_spec(seed));
    TaskModel dense = sparse;
    REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
    std::mt19937_64 rng(seed * 31);
    const auto evidence = random_evidence(sparse, kSlices, rng);
    for (const TaskModel* m : {&sparse, static_cast<const TaskModel*>(&dense)}) {
      CAPTURE(to_string(m->storage));
      // Both steps against one enumeration: the joint table's and the factored one.
      TaskFilter filters[] = {TaskFilter(*m, Engine::kExact, step_options(true)),
                              TaskFilter(*m, Engine::kExact, step_options(false))};
      REQUIRE(filters[0].uses_joint_table());
      REQUIRE_FALSE(filters[1].uses_joint_table());
      const std::size_t T = m->tasks(), S = m->subtasks();
      for (std::size_t t = 1; t <= kSlices; ++t) {
        std::vector<Evidence> prefix(evidence.begin(), evidence.begin() + static_cast<long>(t));
        const auto bf = testing::enumerate(*m, prefix, std::vector<bool>(t, true));
        for (TaskFilter& f : filters) {
          CAPTURE(f.uses_joint_table());
          const auto r = f.update(evidence[t - 1]);
          REQUIRE(r.status == Status::kOk);
          CHECK_FALSE(r.inconsistent);
          double worst = 0.0;
          for (std::size_t k = 0; k < S * T; ++k) worst = std::max(worst, std::fabs(f.belief()[k] - bf.normalised(k)));
          CHECK(worst <= 1e-12);
          CHECK(f.log_likelihood() == doctest::Approx(static_cast<double>(std::log(bf.evidence))).epsilon(1e-12));
        }
        // The one-step prediction: slice t+1 enumerated without evidence (up to 5 slices enumerated).
        if (t == kSlices) continue;
        prefix.push_back(prefix.back());
        std::vector<bool> observed(t + 1, true);
        observed[t] = false;
        const auto next = testing::enumerate(*m, prefix, observed);
        for (const TaskFilter& f : filters) {
          CAPTURE(f.uses_joint_table());
          for (std::size_t s = 0; s < S; ++s) {
            double p = 0.0;
            for (std::size_t i = 0; i < T; ++i) p += next.normalised(s * T + i);
            CHECK(std::fabs(f.predicted_subtasks()[s] - p) <= 1e-12);
          }
        }
      }
    }
  }
}

TEST_CASE("Boyen-Koller: exact in slice 1 and for a single task, its error against exact is reported") {
  constexpr std::size_t kSlices = 5;
  double worst_task = 0.0, worst_subtask = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const TaskModel m = testing::make_synthetic_model(small_spec(seed));
    std::mt19937_64 rng(seed * 17);
    const auto evidence = random_evidence(m, kSlices, rng);
    TaskFilter exact(m, Engine::kExact), bk(m, Engine::kBoyenKoller);
    for (std::size_t t = 0; t < kSlices; ++t) {
      exact.update(evidence[t]);
      bk.update(evidence[t]);
      double dt = 0.0, ds = 0.0;
      for (std::size_t i = 0; i < m.tasks(); ++i) dt = std::max(dt, std::fabs(exact.task_belief()[i] - bk.task_belief()[i]));
      for (std::size_t s = 0; s < m.subtasks(); ++s)
        ds = std::max(ds, std::fabs(exact.subtask_belief()[s] - bk.subtask_belief()[s]));
      if (t == 0) {
        CHECK(dt <= 1e-15);  // the projection comes after the first update's marginals
        CHECK(ds <= 1e-15);
      }
      worst_task = std::max(worst_task, dt);
      worst_subtask = std::max(worst_subtask, ds);
    }
  }
  MESSAGE("Boyen-Koller against exact, 20 random models x 5 slices: max |error| of p(T) = " << worst_task
                                                                                             << ", of p(S) = " << worst_subtask);
  CHECK(worst_task > 0.0);  // the approximation is real on models where T and S are correlated
  CHECK(worst_task < 0.5);

  testing::SyntheticSpec one = small_spec(3);
  one.tasks = 1;
  const TaskModel m = testing::make_synthetic_model(one);
  std::mt19937_64 rng(5);
  const auto evidence = random_evidence(m, 8, rng);
  TaskFilter exact(m, Engine::kExact), bk(m, Engine::kBoyenKoller);
  for (const auto& e : evidence) {
    exact.update(e);
    bk.update(e);
    for (std::size_t k = 0; k < m.subtasks(); ++k) CHECK(std::fabs(exact.belief()[k] - bk.belief()[k]) <= 1e-14);
  }
}

// The joint-table step (joint_table.hpp) against the factored step of the model's storage, slice by slice,
// on models whose |T|·|S| exercises each column block of the product (rows of 8, 16, 24, 32, 56 and 64
// doubles) and each task count of its unrolled loops (|T| = 1 to 4, 8, and 5, 7, 16 at run time):
// the same filter up to rounding, both engines, dense and sparse, with and without back-off and restart.
TEST_CASE("joint table: a small model's step equals the factored step to 1e-12, both engines, dense and sparse") {
  std::vector<TaskModel> models;
  const std::size_t shapes[][2] = {{1, 6}, {2, 4}, {3, 5}, {4, 6}, {5, 5}, {7, 8}, {8, 8}, {2, 32}, {16, 4}, {3, 21}};
  for (const auto& shape : shapes) {
    testing::SyntheticSpec spec = small_spec(shape[0] * 100 + shape[1]);
    spec.tasks = shape[0];
    spec.subtasks = shape[1];
    models.push_back(testing::make_synthetic_model(spec));
  }
  for (std::uint64_t seed = 1; seed <= 3; ++seed) models.push_back(backoff_model(seed));
  io::ModelConfig paper;
  std::string error;
  REQUIRE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", paper, error));
  models.push_back(paper.model);
  constexpr std::size_t kSlices = 12;
  for (std::size_t k = 0; k < models.size(); ++k) {
    TaskModel dense = models[k];
    REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
    for (const TaskModel* m : {static_cast<const TaskModel*>(&models[k]), static_cast<const TaskModel*>(&dense)})
    for (Engine engine : {Engine::kExact, Engine::kBoyenKoller}) {
      CAPTURE(m->tasks());
      CAPTURE(m->subtasks());
      CAPTURE(to_string(m->storage));
      CAPTURE(to_string(engine));
      TaskFilter table(*m, engine), factored(*m, engine, step_options(false));
      REQUIRE(table.uses_joint_table());
      REQUIRE_FALSE(factored.uses_joint_table());
      std::mt19937_64 rng(k * 13 + 5);
      const auto evidence = random_evidence(*m, kSlices, rng);
      double worst = 0.0;
      for (std::size_t t = 0; t < kSlices; ++t) {
        const UpdateResult a = table.update(evidence[t]), b = factored.update(evidence[t]);
        REQUIRE(a.status == b.status);
        CHECK(a.inconsistent == b.inconsistent);
        CHECK(a.evidence_probability == doctest::Approx(b.evidence_probability).epsilon(1e-12));
        CHECK(table.log_likelihood() == doctest::Approx(factored.log_likelihood()).epsilon(1e-12));
        const auto close = [&](std::span<const double> x, std::span<const double> y) {
          REQUIRE(x.size() == y.size());
          for (std::size_t n = 0; n < x.size(); ++n) worst = std::max(worst, std::fabs(x[n] - y[n]));
        };
        close(table.belief(), factored.belief());
        close(table.task_belief(), factored.task_belief());
        close(table.subtask_belief(), factored.subtask_belief());
        close(table.predicted_tasks(), factored.predicted_tasks());
        close(table.predicted_subtasks(), factored.predicted_subtasks());
        if (t == kSlices / 2) {
          table.reset();
          factored.reset();
        }
      }
      CHECK(worst <= 1e-12);
    }
  }
  // Past the bound, and in single precision, the factored step runs.
  testing::SyntheticSpec big = small_spec(1);
  big.tasks = 3;
  big.subtasks = capacity::kJointTableStates / 3 + 1;
  CHECK_FALSE(TaskFilter(testing::make_synthetic_model(big), Engine::kExact).uses_joint_table());
  TaskModel single = paper.model;
  REQUIRE(set_precision(single, Precision::kSingle) == Status::kOk);
  CHECK_FALSE(TaskFilter(single, Engine::kExact).uses_joint_table());
}

TEST_CASE("filter: evidence no state explains is flagged inconsistent, the belief stays finite") {
  testing::SyntheticSpec spec = small_spec(2);
  spec.confusion = 0.0;  // an observed label can only come from a subtask that has it
  TaskModel m = testing::make_synthetic_model(spec);
  // An object label that no subtask has: give the model one more object, unused.
  m.object_names.push_back("unused");
  m.object_channel.labels = m.objects();
  REQUIRE(m.validate() == Status::kOk);
  for (Engine engine : {Engine::kExact, Engine::kBoyenKoller})
  for (bool table : {true, false}) {
    CAPTURE(to_string(engine));
    CAPTURE(table);
    TaskFilter f(m, engine, step_options(table));
    REQUIRE(f.uses_joint_table() == table);
    Evidence e;
    e.reset(m.objects(), m.actions());
    e.set_object(static_cast<long>(m.objects()) - 1);
    e.set_action(-1);
    const std::vector<double> predicted(f.predicted_tasks().begin(), f.predicted_tasks().end());
    const auto r = f.update(e);
    CHECK(r.status == Status::kOk);
    CHECK(r.inconsistent);
    CHECK(r.evidence_probability == 0.0);
    CHECK(f.inconsistent_count() == 1);
    CHECK(std::isfinite(f.log_likelihood()));
    // With every likelihood at the floor, the update keeps the prediction.
    for (std::size_t i = 0; i < m.tasks(); ++i) CHECK(f.task_belief()[i] == doctest::Approx(predicted[i]).epsilon(1e-12));
    for (double p : f.belief()) CHECK(std::isfinite(p));
  }
}

TEST_CASE("filter: malformed evidence is refused and leaves the belief as it was") {
  const TaskModel m = testing::make_synthetic_model(small_spec(4));
  TaskFilter f(m, Engine::kExact);
  Evidence good;
  good.reset(m.objects(), m.actions());
  good.set_object(1);
  good.set_action(1);
  f.update(good);
  const std::vector<double> before(f.belief().begin(), f.belief().end());
  Evidence bad = good;
  bad.object[0] = std::nan("");
  CHECK(f.update(bad).status == Status::kInvalidArgument);
  bad = good;
  bad.action.fill(0.0);
  CHECK(f.update(bad).status == Status::kInvalidArgument);
  bad = good;
  bad.object[1] = -0.5;
  CHECK(f.update(bad).status == Status::kInvalidArgument);
  bad = good;
  bad.objects = m.objects() + 1;  // evidence for another model
  CHECK(f.update(bad).status == Status::kInvalidArgument);
  CHECK(std::equal(before.begin(), before.end(), f.belief().begin()));
  CHECK(f.slices() == 1);
}

TEST_CASE("storage: dense and sparse give the same tables, and validate() catches a broken row") {
  const TaskModel sparse = testing::make_synthetic_model(small_spec(9));
  TaskModel dense = sparse, back = sparse;
  REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
  back = dense;
  REQUIRE(convert_storage(back, Storage::kSparse) == Status::kOk);
  for (std::size_t i = 0; i < sparse.tasks(); ++i)
    for (std::size_t s = 0; s < sparse.subtasks(); ++s)
      for (std::size_t s2 = 0; s2 < sparse.subtasks(); ++s2) {
        CHECK(dense.subtask_transition(i, s, s2) == doctest::Approx(sparse.subtask_transition(i, s, s2)).epsilon(1e-15));
        CHECK(back.subtask_transition(i, s, s2) == doctest::Approx(sparse.subtask_transition(i, s, s2)).epsilon(1e-15));
      }
  TaskModel broken = sparse;
  broken.listed_value[0] += 0.1f;
  std::string detail;
  CHECK(broken.validate(&detail) == Status::kNotNormalised);
  CHECK(detail.find("P(S_t | S_{t-1}=") == 0);
}

// The step's kernels (blocks of 16, 4 and 1 tasks; the joint formed by weigh() or scaled while gathered by
// propagate_weighted(); the background term passed in or summed by propagate(); Boyen-Koller's product
// of marginals formed or not) against the model's reference accessors, term by term:
// out(s2, j) = sum_{s, i} joint(s, i) P(s2 | s, i) P(j | i, s2).
TEST_CASE("propagate, weigh, propagate_weighted and propagate_product equal the reference sum, dense and sparse, the paper's model included") {
  std::vector<TaskModel> models = kernel_models();
  const std::size_t n = models.size();
  for (std::size_t k = 0; k < n; ++k) {
    TaskModel dense = models[k];
    REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
    models.push_back(std::move(dense));
  }
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const TaskModel& m : models) {
    const std::size_t T = m.tasks(), S = m.subtasks();
    CAPTURE(T);
    CAPTURE(S);
    CAPTURE(to_string(m.storage));
    std::vector<double> prior(S * T), weight(S);
    double total = 0.0;
    for (double& p : prior) total += (p = u(rng));
    for (double& p : prior) p /= total;
    for (double& w : weight) w = 0.1 + 2.0 * u(rng);
    std::vector<double> joint(S * T), tasks(T), background(T), reference(S * T, 0.0);
    weigh(m, prior.data(), weight.data(), joint.data(), tasks.data(), background.data());
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i) {
        CHECK(joint[s * T + i] == prior[s * T + i] * weight[s]);
        for (std::size_t s2 = 0; s2 < S; ++s2)
          for (std::size_t j = 0; j < T; ++j)
            reference[s2 * T + j] += joint[s * T + i] * m.joint_transition(i, s, j, s2);
      }
    for (std::size_t i = 0; i < T; ++i) {
      double sum = 0.0;
      for (std::size_t s = 0; s < S; ++s) sum += joint[s * T + i];
      CHECK(tasks[i] == doctest::Approx(sum).epsilon(1e-14));
    }
    // Every way of running the step, with the marginals it writes.
    std::vector<double> out_plain(S * T), out_known(S * T), out_weighted(S * T), no_joint_tasks(T), no_joint_bg(T);
    std::vector<double> t_plain(T), s_plain(S), t_known(T), s_known(S), t_weighted(T), s_weighted(S);
    propagate(m, joint.data(), out_plain.data(), t_plain.data(), s_plain.data());
    propagate(m, joint.data(), out_known.data(), t_known.data(), s_known.data(), background.data());
    weigh(m, prior.data(), weight.data(), nullptr, no_joint_tasks.data(), no_joint_bg.data());
    propagate_weighted(m, prior.data(), weight.data(), out_weighted.data(), t_weighted.data(), s_weighted.data(),
                       no_joint_bg.data());
    // Boyen-Koller's product of marginals, formed and not.
    std::vector<double> product(S * T), out_product(S * T), out_formed(S * T), t_product(T), s_product(S);
    std::vector<double> sub(S), task(T);
    for (double& p : sub) p = u(rng);
    for (double& p : task) p = u(rng);
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i) product[s * T + i] = sub[s] * task[i];
    propagate(m, product.data(), out_formed.data());
    propagate_product(m, sub.data(), task.data(), out_product.data(), t_product.data(), s_product.data());
    // The same sums in another order of fused multiply-adds (the SIMD clones may contract them): equal to
    // rounding, not bit for bit.
    for (std::size_t k = 0; k < S * T; ++k) CHECK(out_product[k] == doctest::Approx(out_formed[k]).epsilon(1e-14));
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      double sum = 0.0;
      for (std::size_t j = 0; j < T; ++j) sum += out_formed[s2 * T + j];
      CHECK(s_product[s2] == doctest::Approx(sum).epsilon(1e-13));
    }
    double worst = 0.0;
    for (std::size_t k = 0; k < S * T; ++k) {
      for (const auto* out : {&out_plain, &out_known, &out_weighted}) {
        worst = std::max(worst, std::fabs((*out)[k] - reference[k]));
      }
      CHECK(out_weighted[k] == out_known[k]);  // the same products, only not stored in between
    }
    CHECK(worst <= 1e-15);
    for (std::size_t i = 0; i < T; ++i) {
      CHECK(no_joint_tasks[i] == tasks[i]);
      if (m.storage == Storage::kSparse) CHECK(no_joint_bg[i] == background[i]);
      double sum = 0.0;
      for (std::size_t s2 = 0; s2 < S; ++s2) sum += reference[s2 * T + i];
      CHECK(t_weighted[i] == doctest::Approx(sum).epsilon(1e-13));
      CHECK(t_plain[i] == doctest::Approx(sum).epsilon(1e-13));
    }
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      double sum = 0.0;
      for (std::size_t j = 0; j < T; ++j) sum += reference[s2 * T + j];
      CHECK(s_weighted[s2] == doctest::Approx(sum).epsilon(1e-13));
      CHECK(s_known[s2] == doctest::Approx(sum).epsilon(1e-13));
    }
  }
}

// --- Single precision -------------------------------------------------------------------------------------

namespace {

// The bench's largest model: |T| = 64, |S| = 2048, 8 listed successors, listed task switches.
TaskModel largest_synthetic() {
  testing::SyntheticSpec spec;
  spec.tasks = 64;
  spec.subtasks = 2048;
  spec.successors = 8;
  spec.seed = 1000 + 64 * 7 + 2048;
  return testing::make_synthetic_model(spec);
}

// Evidence of the model's own subtasks, every fourth slice soft (the top pair at 0.6, the rest spread).
std::vector<Evidence> subtask_evidence(const TaskModel& m, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, m.subtasks() - 1);
  std::vector<Evidence> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t s = pick(rng);
    out[k].reset(m.objects(), m.actions());
    out[k].set_action(m.subtask_action[s]);
    out[k].set_object(m.subtask_object[s]);
    if (k % 4 == 3) {
      for (double& p : out[k].object) p = 0.4 / static_cast<double>(m.objects());
      out[k].object[m.subtask_object[s]] += 0.6;
    }
  }
  return out;
}

}  // namespace

// The single-precision kernels against the model's reference accessors summed in double, term by term, on
// the same (float) joint: every output entry within 1e-6 of itself (measured: 1.7e-7), the marginals likewise.
TEST_CASE("single precision: weigh, propagate, propagate_weighted and propagate_product equal the reference sum within 1e-6 relative") {
  std::vector<TaskModel> models = kernel_models();
  REQUIRE(models.back().storage == Storage::kSparse);  // the paper's
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (TaskModel& m : models) {
    REQUIRE(set_precision(m, Precision::kSingle) == Status::kOk);
    REQUIRE(m.validate() == Status::kOk);
    const std::size_t T = m.tasks(), S = m.subtasks();
    CAPTURE(T);
    CAPTURE(S);
    std::vector<float> prior(S * T), weight(S), joint(S * T), sub(S), task(T);
    double total = 0.0;
    for (float& p : prior) total += (p = static_cast<float>(u(rng)));
    for (float& p : prior) p = static_cast<float>(p / total);
    for (float& w : weight) w = static_cast<float>(0.1 + 2.0 * u(rng));
    for (float& p : sub) p = static_cast<float>(u(rng));
    for (float& p : task) p = static_cast<float>(u(rng));
    for (std::size_t k = 0; k < S * T; ++k) joint[k] = prior[k] * weight[k / T];
    // Reference, in double from the double tables: the weighted joint and the product of marginals.
    std::vector<double> ref(S * T, 0.0), ref_product(S * T, 0.0), ref_tasks(T, 0.0), ref_background(T, 0.0);
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i) {
        const double b = static_cast<double>(joint[s * T + i]);
        const double bp = static_cast<double>(sub[s]) * static_cast<double>(task[i]);
        ref_tasks[i] += b;
        ref_background[i] += b * m.subtask_background[s * T + i];
        for (std::size_t s2 = 0; s2 < S; ++s2)
          for (std::size_t j = 0; j < T; ++j) {
            const double p = m.joint_transition(i, s, j, s2);
            ref[s2 * T + j] += b * p;
            ref_product[s2 * T + j] += bp * p;
          }
      }
    std::vector<double> tasks(T), background(T);
    weigh(m, prior.data(), weight.data(), tasks.data(), background.data());
    for (std::size_t i = 0; i < T; ++i) {
      CHECK(std::fabs(tasks[i] - ref_tasks[i]) <= 1e-6 * ref_tasks[i]);
      CHECK(std::fabs(background[i] - ref_background[i]) <= 1e-6 * ref_background[i]);
    }
    std::vector<float> out_weighted(S * T), out_plain(S * T), out_product(S * T);
    std::vector<double> tw(T), sw(S), tp(T), sp(S), tq(T), sq(S);
    propagate_weighted(m, prior.data(), weight.data(), out_weighted.data(), tw.data(), sw.data(), background.data());
    propagate(m, joint.data(), out_plain.data(), tp.data(), sp.data());
    propagate_product(m, sub.data(), task.data(), out_product.data(), tq.data(), sq.data());
    auto check_out = [&](const std::vector<float>& out, const std::vector<double>& r, const std::vector<double>& t,
                         const std::vector<double>& s) {
      for (std::size_t k = 0; k < S * T; ++k) {
        const double e = std::fabs(static_cast<double>(out[k]) - r[k]) / r[k];
        worst = std::max(worst, e);
        CHECK(e <= 1e-6);
      }
      for (std::size_t j = 0; j < T; ++j) {
        double sum = 0.0;
        for (std::size_t s2 = 0; s2 < S; ++s2) sum += r[s2 * T + j];
        CHECK(std::fabs(t[j] - sum) <= 1e-6 * sum);
      }
      for (std::size_t s2 = 0; s2 < S; ++s2) {
        double sum = 0.0;
        for (std::size_t j = 0; j < T; ++j) sum += r[s2 * T + j];
        CHECK(std::fabs(s[s2] - sum) <= 1e-6 * sum);
      }
    };
    check_out(out_weighted, ref, tw, sw);
    check_out(out_plain, ref, tp, sp);
    check_out(out_product, ref_product, tq, sq);
  }
  MESSAGE("single-precision kernels against the double reference: max relative error of an entry " << worst);
}

// Per-step normalisation keeps the single-precision filter next to the double one: on the bench's largest
// model and on the paper's model forced to single precision, 50 slices with both engines, every task and
// subtask marginal (belief and one-step prediction) and the joint within 1e-6, the log-likelihood within
// 1e-7 of itself (measured: about 6e-8 and 1e-8; docs/dbn.md).
TEST_CASE("single precision: the filter agrees with the double filter within 1e-6 over 50 slices, |T| = 64, |S| = 2048 and the paper's model") {
  io::ModelConfig paper;
  std::string error;
  REQUIRE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", paper, error));
  std::vector<TaskModel> models{largest_synthetic(), paper.model};
  for (const TaskModel& m : models) {
    REQUIRE(m.precision == Precision::kDouble);
    TaskModel single = m;
    REQUIRE(set_precision(single, Precision::kSingle) == Status::kOk);
    const auto evidence = subtask_evidence(m, 50, 11);
    for (Engine engine : {Engine::kExact, Engine::kBoyenKoller}) {
      const std::string name = to_string(engine);
      CAPTURE(m.tasks());
      CAPTURE(name);
      TaskFilter d(m, engine), f(single, engine);
      double worst_task = 0.0, worst_subtask = 0.0, worst_ll = 0.0, worst_joint = 0.0;
      for (const Evidence& e : evidence) {
        const auto rd = d.update(e), rf = f.update(e);
        REQUIRE(rd.status == Status::kOk);
        REQUIRE(rf.status == Status::kOk);
        CHECK(rd.inconsistent == rf.inconsistent);
        for (std::size_t i = 0; i < m.tasks(); ++i) {
          worst_task = std::max(worst_task, std::fabs(d.task_belief()[i] - f.task_belief()[i]));
          worst_task = std::max(worst_task, std::fabs(d.predicted_tasks()[i] - f.predicted_tasks()[i]));
        }
        for (std::size_t s = 0; s < m.subtasks(); ++s) {
          worst_subtask = std::max(worst_subtask, std::fabs(d.subtask_belief()[s] - f.subtask_belief()[s]));
          worst_subtask = std::max(worst_subtask, std::fabs(d.predicted_subtasks()[s] - f.predicted_subtasks()[s]));
        }
        worst_ll = std::max(worst_ll, std::fabs(d.log_likelihood() - f.log_likelihood()) / std::fabs(d.log_likelihood()));
      }
      const auto bd = d.belief(), bf = f.belief();
      for (std::size_t k = 0; k < bd.size(); ++k) worst_joint = std::max(worst_joint, std::fabs(bd[k] - bf[k]));
      MESSAGE("single against double, |T| = " << m.tasks() << ", |S| = " << m.subtasks() << ", " << name
                                              << ", 50 slices: max |dp(T)| " << worst_task << ", max |dp(S)| "
                                              << worst_subtask << ", max relative d log-likelihood " << worst_ll
                                              << ", max |d joint| after slice 50 " << worst_joint);
      CHECK(worst_task <= 1e-6);
      CHECK(worst_subtask <= 1e-6);
      CHECK(worst_ll <= 1e-7);
      CHECK(worst_joint <= 1e-6);
    }
  }
}

TEST_CASE("precision: set_precision, preferred_precision, validate and convert_storage keep it consistent") {
  TaskModel m = testing::make_synthetic_model(small_spec(5));
  CHECK(m.precision == Precision::kDouble);
  CHECK(preferred_precision(m) == Precision::kDouble);
  REQUIRE(set_precision(m, Precision::kSingle) == Status::kOk);
  CHECK(m.validate() == Status::kOk);
  CHECK(m.single.task_entry_from.size() == m.task_entry_from.size());
  TaskModel broken = m;
  broken.single.task_stay.pop_back();
  std::string detail;
  CHECK(broken.validate(&detail) == Status::kInvalidArgument);
  CHECK(detail.find("single-precision") == 0);
  // Dense storage has no single-precision step: converting drops to double, and single is refused.
  TaskModel dense = m;
  REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
  CHECK(dense.precision == Precision::kDouble);
  CHECK(dense.single.task_stay.empty());
  CHECK(set_precision(dense, Precision::kSingle) == Status::kInvalidArgument);
  dense.precision = Precision::kSingle;
  CHECK(dense.validate() == Status::kInvalidArgument);
  // Back to sparse the precision is double until asked again; the tables follow set_listed_transitions().
  REQUIRE(set_precision(m, Precision::kDouble) == Status::kOk);
  CHECK(m.single.subtask_background.empty());
  // The rule of `auto`: |T|·|S| against capacity::kSinglePrecisionStates, sparse only.
  const TaskModel big = largest_synthetic();
  CHECK(big.tasks() * big.subtasks() >= capacity::kSinglePrecisionStates);
  CHECK(preferred_precision(big) == Precision::kSingle);
  testing::SyntheticSpec mid;
  mid.tasks = 16;
  mid.subtasks = 256;
  CHECK(preferred_precision(testing::make_synthetic_model(mid)) == Precision::kDouble);
  mid.subtasks = 2048;
  CHECK(preferred_precision(testing::make_synthetic_model(mid)) == Precision::kSingle);
}

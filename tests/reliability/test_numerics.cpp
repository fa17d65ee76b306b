// The numerics under attack: the task DBN fed adversarial soft evidence — zeros, NaN, +-inf, negative
// values, denormals, 1e300, vectors that sum to 0 or overflow, labels no task explains — by both engines
// in both precisions. After every step the belief must be finite and normalised, and every bad vector
// must be refused (a status, counted), never used. TASKREC_NUMERICS_STEPS sets the steps per
// configuration (default 20000; docs/reliability.md records a run of 10^6).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/io/model_config.hpp"

using namespace taskrec;

namespace {

enum class Attack { kValid, kZero, kNaN, kInf, kNegInf, kNegative, kDenormal, kHuge, kOverflowSum, kUnexplained };
constexpr int kAttacks = 10;

// Fills one side of the evidence with attack `a`; returns whether the vector is valid evidence.
bool fill(Attack a, double* v, std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (std::size_t k = 0; k < n; ++k) v[k] = u(rng);
  const std::size_t at = pick(rng);
  switch (a) {
    case Attack::kValid: return true;
    case Attack::kZero: for (std::size_t k = 0; k < n; ++k) v[k] = 0.0; return false;
    case Attack::kNaN: v[at] = std::numeric_limits<double>::quiet_NaN(); return false;
    case Attack::kInf: v[at] = std::numeric_limits<double>::infinity(); return false;
    case Attack::kNegInf: v[at] = -std::numeric_limits<double>::infinity(); return false;
    case Attack::kNegative: v[at] = -u(rng) - 1e-300; return false;
    case Attack::kDenormal: for (std::size_t k = 0; k < n; ++k) v[k] = 4.9e-324 * static_cast<double>(k % 3); return true;
    case Attack::kHuge: for (std::size_t k = 0; k < n; ++k) v[k] = 1e300 * u(rng); return true;
    case Attack::kOverflowSum: for (std::size_t k = 0; k < n; ++k) v[k] = 1e308; return false;
    case Attack::kUnexplained: for (std::size_t k = 0; k < n; ++k) v[k] = 0.0; v[at] = 1.0; return true;
  }
  return true;
}

bool any_positive(const double* v, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k)
    if (v[k] > 0) return true;
  return false;
}

// TASKREC_NUMERICS_STEPS, or `fallback` when it is unset.
long numerics_steps(long fallback) {
  const char* env = std::getenv("TASKREC_NUMERICS_STEPS");
  return env ? std::atol(env) : fallback;
}

// Whether the task belief is finite, non-negative and sums to 1 within 1e-6.
bool belief_normalised(const dbn::TaskRecognizer& rec) {
  double sum = 0;
  bool finite = true;
  for (double p : rec.filter().task_belief()) {
    finite = finite && std::isfinite(p) && p >= 0;
    sum += p;
  }
  return finite && std::fabs(sum - 1.0) <= 1e-6;
}

// run(model, recognizer, label) for `base` in both precisions (double, single) and both engines (exact,
// Boyen-Koller); `label` names the configuration ("double engine 0") for the test's message.
template <typename Run>
void for_each_filter(const dbn::TaskModel& base, const dbn::RecognizerOptions& recognition, Run run) {
  for (dbn::Precision precision : {dbn::Precision::kDouble, dbn::Precision::kSingle}) {
    dbn::TaskModel m = base;
    REQUIRE(dbn::set_precision(m, precision) == Status::kOk);
    for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
      const std::string precision_name = to_string(precision);
      CAPTURE(precision_name);
      CAPTURE(static_cast<int>(engine));
      dbn::RecognizerOptions options = recognition;
      options.engine = engine;
      dbn::TaskRecognizer rec(m, options);
      run(m, rec, precision_name + " engine " + std::to_string(static_cast<int>(engine)));
    }
  }
}

}  // namespace

TEST_CASE("DBN numerics: adversarial evidence leaves the belief finite and normalised, both engines and precisions") {
  io::ModelConfig cfg;
  std::string error;
  REQUIRE_MESSAGE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", cfg, error), error);
  const long steps = numerics_steps(20000);
  for_each_filter(cfg.model, cfg.recognition, [&](const dbn::TaskModel& m, dbn::TaskRecognizer& rec,
                                                  const std::string& label) {
    std::mt19937_64 rng(14);
    std::uniform_int_distribution<int> attack(0, kAttacks - 1);
    long refused = 0, bad = 0, accepted = 0, inconsistent = 0, unnormalised = 0;
    dbn::Evidence e;
    for (long step = 0; step < steps; ++step) {
      e.reset(m.objects(), m.actions());
      const bool ok_object = fill(static_cast<Attack>(attack(rng)), e.object.data(), m.objects(), rng);
      const bool ok_action = fill(static_cast<Attack>(attack(rng)), e.action.data(), m.actions(), rng);
      const bool valid = ok_object && ok_action && any_positive(e.object.data(), m.objects()) &&
                         any_positive(e.action.data(), m.actions());
      bad += !valid;
      const dbn::StepReport r = rec.observe(e);
      if (!valid) refused += r.status == Status::kInvalidArgument;
      if (!valid && r.accepted) break;  // a bad vector used: reported below
      accepted += r.accepted;
      inconsistent += r.accepted && r.update.inconsistent;
      if (!belief_normalised(rec)) {
        ++unnormalised;
        break;
      }
      if (rec.filter().slices() >= 200) rec.reset();  // long runs stay within realistic slice counts
    }
    CHECK(unnormalised == 0);
    CHECK(refused == bad);  // every bad vector refused with a status, none silently used
    CHECK(accepted > 0);
    MESSAGE(label << ": " << steps << " steps, " << bad << " bad vectors refused, " << accepted << " accepted ("
                  << inconsistent << " inconsistent)");
  });
}

TEST_CASE("DBN numerics: labels no task explains (zero likelihood under every task) are flagged inconsistent, the belief stays normalised") {
  io::ModelConfig cfg;
  std::string error;
  REQUIRE_MESSAGE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", cfg, error), error);
  // Exact channels: an observed (action, object) pair that no subtask has then has likelihood 0 under
  // every subtask of every task, so p(e_t | e_1..t-1) = 0 exactly.
  dbn::TaskModel base = cfg.model;
  base.object_channel.confusion = 0.0;
  base.object_channel.matrix.clear();
  base.action_channel.confusion = 0.0;
  base.action_channel.matrix.clear();
  std::vector<std::pair<std::size_t, std::size_t>> explained, unexplained;
  for (std::size_t a = 1; a < base.actions(); ++a) {
    for (std::size_t o = 1; o < base.objects(); ++o) {
      bool any = false;
      for (std::size_t s = 0; s < base.subtasks(); ++s) any = any || (base.subtask_action[s] == a && base.subtask_object[s] == o);
      (any ? explained : unexplained).emplace_back(a, o);
    }
  }
  REQUIRE(!explained.empty());
  REQUIRE(!unexplained.empty());
  const long steps = numerics_steps(4000);
  for_each_filter(base, cfg.recognition, [&](const dbn::TaskModel& m, dbn::TaskRecognizer& rec,
                                             const std::string& label) {
    std::mt19937_64 rng(15);
    long sent = 0, flagged = 0, unnormalised = 0, explained_flagged = 0;
    dbn::Evidence e;
    for (long step = 0; step < steps; ++step) {
      // Every other step a pair no task explains, else one a task does (so the belief has somewhere to be).
      const bool bad = step % 2 == 1;
      const auto& list = bad ? unexplained : explained;
      const auto [a, o] = list[std::uniform_int_distribution<std::size_t>(0, list.size() - 1)(rng)];
      e.reset(m.objects(), m.actions());
      e.action[a] = 1.0;
      e.object[o] = 1.0;
      const std::size_t before = rec.filter().inconsistent_count();
      const dbn::StepReport r = rec.observe(e);
      if (!r.accepted) continue;  // the segmentation rule: the same observation as the step before
      const bool counted = rec.filter().inconsistent_count() == before + 1;
      if (bad) {
        ++sent;
        flagged += r.update.inconsistent && counted && r.update.evidence_probability == 0.0;
      } else {
        explained_flagged += r.update.inconsistent;
      }
      if (!belief_normalised(rec)) {
        ++unnormalised;
        break;
      }
      if (rec.filter().slices() >= 200) rec.reset();
    }
    CHECK(unnormalised == 0);
    CHECK(sent > 0);
    CHECK(flagged == sent);  // each reported: inconsistent, counted, its probability 0 before the floor
    MESSAGE(label << ": " << steps << " steps, " << sent << " unexplained observations, all flagged inconsistent; "
                  << explained_flagged << " explained ones flagged after an unexplained one");
  });
}

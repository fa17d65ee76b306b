#pragma once
// A left-to-right hidden Markov model with diagonal-Gaussian (or Gaussian-mixture) emissions, one per gesture, and the scaled
// forward algorithm (Rabiner 1989): the forward variables are renormalised every frame and the
// log-likelihood is the sum of the logs of the normalisers, so a window of any length neither underflows nor
// overflows. Emissions are evaluated in log space and shifted by their largest value before exponentiation.
// Fixed arrays (algo/capacity.hpp); nothing allocates.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

struct GaussianHmm {
  static constexpr std::size_t M = capacity::kMaxMixtures;
  static constexpr std::size_t D = capacity::kMaxFeatureDims;
  std::size_t states = 0;
  std::size_t dims = 0;
  // Gaussian components per state, [1, kMaxMixtures]: each state's emission is the mixture
  // sum_m weight(s, m) N(x; mean(s, m), diag(variance(s, m))). One component is a plain Gaussian.
  std::size_t mixtures = 1;
  // p(state at the first frame); a left-to-right model starts in state 0.
  std::array<double, capacity::kMaxHmmStates> initial{};
  // transition[i * kMaxHmmStates + j] = p(j at t+1 | i at t). Left-to-right: nonzero only for j = i, i+1.
  std::array<double, capacity::kMaxHmmStates * capacity::kMaxHmmStates> transition{};
  // weight[s * M + m]; component 0 has weight 1 by default, so a model that sets only means and variances
  // of component 0 is a one-Gaussian model.
  std::array<double, capacity::kMaxHmmStates * M> weight = one_component();
  // mean and variance of component m of state s, feature d: [(s * M + m) * D + d].
  std::array<double, capacity::kMaxHmmStates * M * D> mean{};
  std::array<double, capacity::kMaxHmmStates * M * D> variance{};

  double& a(std::size_t i, std::size_t j) { return transition[i * capacity::kMaxHmmStates + j]; }
  double a(std::size_t i, std::size_t j) const { return transition[i * capacity::kMaxHmmStates + j]; }
  double& w(std::size_t s, std::size_t m) { return weight[s * M + m]; }
  double w(std::size_t s, std::size_t m) const { return weight[s * M + m]; }
  double& mu(std::size_t s, std::size_t d, std::size_t m = 0) { return mean[(s * M + m) * D + d]; }
  double mu(std::size_t s, std::size_t d, std::size_t m = 0) const { return mean[(s * M + m) * D + d]; }
  double& var(std::size_t s, std::size_t d, std::size_t m = 0) { return variance[(s * M + m) * D + d]; }
  double var(std::size_t s, std::size_t d, std::size_t m = 0) const { return variance[(s * M + m) * D + d]; }

  // log N(x; mean(s, m), diag(variance(s, m))) of one component, without its weight.
  double log_component(std::size_t s, std::size_t m, const double* x) const {
    constexpr double kLog2Pi = 1.8378770664093453;
    double l = 0;
    for (std::size_t d = 0; d < dims; ++d) {
      const double v = var(s, d, m);
      const double r = x[d] - mu(s, d, m);
      l -= 0.5 * (kLog2Pi + std::log(v) + r * r / v);
    }
    return l;
  }
  // log p(x | state s); x has `dims` values. One component: its log density exactly; several: the
  // log-sum-exp of log weight + log density, shifted by the largest term. `responsibility`, when given,
  // gets each component's share of the emission (M values summing to 1; all 0 where no component explains x).
  double log_emission(std::size_t s, const double* x, double* responsibility = nullptr) const {
    if (mixtures <= 1) {
      if (responsibility) responsibility[0] = 1;
      return log_component(s, 0, x);
    }
    std::array<double, M> l{};
    double top = -INFINITY;
    for (std::size_t m = 0; m < mixtures; ++m) {
      l[m] = w(s, m) > 0 ? std::log(w(s, m)) + log_component(s, m, x) : -INFINITY;
      top = std::max(top, l[m]);
    }
    if (!std::isfinite(top)) {
      if (responsibility) std::fill(responsibility, responsibility + mixtures, 0.0);
      return top;
    }
    double sum = 0;
    for (std::size_t m = 0; m < mixtures; ++m) sum += l[m] = std::exp(l[m] - top);
    if (responsibility) {
      for (std::size_t m = 0; m < mixtures; ++m) responsibility[m] = l[m] / sum;
    }
    return top + std::log(sum);
  }

 private:
  static constexpr std::array<double, capacity::kMaxHmmStates * M> one_component() {
    std::array<double, capacity::kMaxHmmStates * M> w{};
    for (std::size_t s = 0; s < capacity::kMaxHmmStates; ++s) w[s * M] = 1;
    return w;
  }
};

// The emissions of a set of models, with each component's constants computed once (log weight
// - 0.5 (D log 2 pi + sum log var), and 1 / var): what the recogniser and the spotter evaluate every frame.
// States are numbered across the models in order (model g's state j is offset(g) + j). Fixed arrays.
class EmissionTable {
 public:
  // The models must be valid and share dims (validate_model_set); kCapacityExceeded past
  // kMaxThresholdStates states.
  Status configure(const GaussianHmm* models, std::size_t count);
  std::size_t states() const { return states_; }
  // log p(x | state k) for every state k into out[0..states()).
  void log_emissions(const double* x, double* out) const;

 private:
  std::size_t states_ = 0;
  std::size_t dims_ = 0;
  std::size_t components_ = 0;
  static_assert(capacity::kMaxEmissionComponents <= 0xffff, "component indices are 16-bit");
  std::array<std::uint16_t, capacity::kMaxThresholdStates + 1> first_{};  // state k: [first_[k], first_[k+1])
  std::array<double, capacity::kMaxEmissionComponents> log_const_{};
  std::array<std::array<double, capacity::kMaxFeatureDims>, capacity::kMaxEmissionComponents> mean_{}, inv_var_{};
};

// Sizes in range, probabilities non-negative, rows and mixture weights summing to one, variances positive.
Status validate(const GaussianHmm& hmm);
// A set of gesture models for one recogniser: each valid, all over the same dims, their states summing to
// at most kMaxThresholdStates (kCapacityExceeded). `count` must be in [1, kMaxGestures].
Status validate_model_set(const GaussianHmm* models, std::size_t count);

// Where a path may end: anywhere (a window that holds part of a gesture), or in the last state (a
// segmented instance that holds the whole gesture).
enum class EndRule : bool { kAnyState, kFinalState };

// The scaled forward algorithm over frames 0..n-1; `log_b(t, j)` gives log p(x_t | state j) (0 for a
// missing frame: the observation is marginalised). Returns log p(x_0..x_{n-1}); -inf when no path explains
// the frames (n = 0 gives 0).
template <class LogEmission>
double forward_log_likelihood(const GaussianHmm& hmm, std::size_t n, EndRule end, LogEmission&& log_b) {
  constexpr std::size_t S = capacity::kMaxHmmStates;
  std::array<double, S> alpha{};
  std::array<double, S> next{};
  std::array<double, S> lb{};
  const std::size_t N = hmm.states;
  double log_likelihood = 0;
  for (std::size_t t = 0; t < n; ++t) {
    // The shift is the largest log emission among the states a path can be in: a state no path reaches
    // must not set it, or the reachable ones could underflow to zero.
    double m = -INFINITY;
    for (std::size_t j = 0; j < N; ++j) {
      double pre = 0;
      if (t == 0) {
        pre = hmm.initial[j];
      } else {
        // Left-to-right: only j and j-1 lead to j.
        pre = alpha[j] * hmm.a(j, j);
        if (j > 0) pre += alpha[j - 1] * hmm.a(j - 1, j);
      }
      next[j] = pre;
      lb[j] = pre > 0 ? log_b(t, j) : -INFINITY;
      if (lb[j] > m) m = lb[j];
    }
    if (!std::isfinite(m)) return -INFINITY;
    double c = 0;
    for (std::size_t j = 0; j < N; ++j) {
      next[j] = next[j] > 0 ? next[j] * std::exp(lb[j] - m) : 0.0;
      c += next[j];
    }
    if (!(c > 0)) return -INFINITY;
    for (std::size_t j = 0; j < N; ++j) alpha[j] = next[j] / c;
    log_likelihood += std::log(c) + m;
  }
  if (n > 0 && end == EndRule::kFinalState) {
    const double last = alpha[N - 1];
    if (!(last > 0)) return -INFINITY;
    log_likelihood += std::log(last);
  }
  return log_likelihood;
}

// The same over `n` frames stored contiguously, `stride` doubles apart (the first `dims` are used).
double log_likelihood(const GaussianHmm& hmm, const double* frames, std::size_t stride, std::size_t n,
                      EndRule end);

// A left-to-right model with `states` states over `dims` features: each state keeps itself with
// probability 1 - 1/frames_per_state, unit variances, zero means. The starting point of training and tests.
GaussianHmm make_left_to_right(std::size_t states, std::size_t dims, double frames_per_state);

}  // namespace taskrec::actions

#pragma once
// A left-to-right hidden Markov model with diagonal-Gaussian emissions, one per gesture, and the scaled
// forward algorithm (Rabiner 1989): the forward variables are renormalised every frame and the
// log-likelihood is the sum of the logs of the normalisers, so a window of any length neither underflows nor
// overflows. Emissions are evaluated in log space and shifted by their largest value before exponentiation.
// Fixed arrays (algo/capacity.hpp); nothing allocates.
#include <array>
#include <cmath>
#include <cstddef>

#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

struct GaussianHmm {
  std::size_t states = 0;
  std::size_t dims = 0;
  // p(state at the first frame); a left-to-right model starts in state 0.
  std::array<double, capacity::kMaxHmmStates> initial{};
  // transition[i * kMaxHmmStates + j] = p(j at t+1 | i at t). Left-to-right: nonzero only for j = i, i+1.
  std::array<double, capacity::kMaxHmmStates * capacity::kMaxHmmStates> transition{};
  std::array<double, capacity::kMaxHmmStates * capacity::kMaxFeatureDims> mean{};
  std::array<double, capacity::kMaxHmmStates * capacity::kMaxFeatureDims> variance{};

  double& a(std::size_t i, std::size_t j) { return transition[i * capacity::kMaxHmmStates + j]; }
  double a(std::size_t i, std::size_t j) const { return transition[i * capacity::kMaxHmmStates + j]; }
  double& mu(std::size_t s, std::size_t d) { return mean[s * capacity::kMaxFeatureDims + d]; }
  double mu(std::size_t s, std::size_t d) const { return mean[s * capacity::kMaxFeatureDims + d]; }
  double& var(std::size_t s, std::size_t d) { return variance[s * capacity::kMaxFeatureDims + d]; }
  double var(std::size_t s, std::size_t d) const { return variance[s * capacity::kMaxFeatureDims + d]; }

  // log N(x; mean_s, diag(variance_s)); x has `dims` values.
  double log_emission(std::size_t s, const double* x) const {
    constexpr double kLog2Pi = 1.8378770664093453;
    double l = 0;
    for (std::size_t d = 0; d < dims; ++d) {
      const double v = var(s, d);
      const double r = x[d] - mu(s, d);
      l -= 0.5 * (kLog2Pi + std::log(v) + r * r / v);
    }
    return l;
  }
};

// Sizes in range, probabilities non-negative, rows summing to one, variances positive.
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

// The scaled forward algorithm against brute-force enumeration of every state path; Baum-Welch against its
// own guarantee (the likelihood never decreases) and against the model that generated the data.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "algo/actions/hmm.hpp"
#include "algo/actions/train.hpp"

using namespace taskrec::actions;
using taskrec::Status;

namespace {

GaussianHmm tiny_model() {
  GaussianHmm h = make_left_to_right(3, 2, 3.0);
  h.a(0, 0) = 0.6; h.a(0, 1) = 0.4;
  h.a(1, 1) = 0.8; h.a(1, 2) = 0.2;
  const double mu[3][2] = {{0.0, 1.0}, {2.0, -1.0}, {-1.0, 0.5}};
  const double var[3][2] = {{0.5, 1.0}, {0.3, 0.8}, {1.2, 0.4}};
  for (int s = 0; s < 3; ++s) {
    for (int d = 0; d < 2; ++d) {
      h.mu(s, d) = mu[s][d];
      h.var(s, d) = var[s][d];
    }
  }
  return h;
}

// p(x) = sum over all S^T paths of pi(s0) b(s0, x0) prod a(s_{t-1}, s_t) b(s_t, x_t), straight from the
// definition, in plain probabilities (fine for 6 frames).
double brute_force_likelihood(const GaussianHmm& h, const std::vector<double>& x, std::size_t T, bool final_only) {
  const std::size_t S = h.states;
  std::size_t paths = 1;
  for (std::size_t t = 0; t < T; ++t) paths *= S;
  double total = 0;
  std::vector<std::size_t> s(T);
  for (std::size_t code = 0; code < paths; ++code) {
    std::size_t c = code;
    for (std::size_t t = 0; t < T; ++t) {
      s[t] = c % S;
      c /= S;
    }
    if (final_only && s[T - 1] != S - 1) continue;
    double p = h.initial[s[0]];
    for (std::size_t t = 0; t < T; ++t) {
      if (t > 0) p *= h.a(s[t - 1], s[t]);
      double b = 1;
      for (std::size_t d = 0; d < h.dims; ++d) {
        const double v = h.var(s[t], d), r = x[t * h.dims + d] - h.mu(s[t], d);
        b *= std::exp(-0.5 * r * r / v) / std::sqrt(2 * M_PI * v);
      }
      p *= b;
    }
    total += p;
  }
  return total;
}

std::vector<double> sample(const GaussianHmm& h, std::size_t T, std::mt19937& rng) {
  std::vector<double> x(T * h.dims);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  std::size_t s = 0;
  for (std::size_t t = 0; t < T; ++t) {
    if (t > 0 && s + 1 < h.states && u(rng) > h.a(s, s)) ++s;
    for (std::size_t d = 0; d < h.dims; ++d) x[t * h.dims + d] = h.mu(s, d) + std::sqrt(h.var(s, d)) * n(rng);
  }
  return x;
}

}  // namespace

TEST_CASE("the scaled forward algorithm equals brute-force enumeration of state paths") {
  const GaussianHmm h = tiny_model();
  REQUIRE(validate(h) == Status::kOk);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const std::size_t T = 6;
    const std::vector<double> x = sample(h, T, rng);
    const double any = log_likelihood(h, x.data(), 2, T, EndRule::kAnyState);
    const double fin = log_likelihood(h, x.data(), 2, T, EndRule::kFinalState);
    CHECK(any == doctest::Approx(std::log(brute_force_likelihood(h, x, T, false))).epsilon(1e-10));
    CHECK(fin == doctest::Approx(std::log(brute_force_likelihood(h, x, T, true))).epsilon(1e-10));
  }
}

TEST_CASE("the scaled forward algorithm neither underflows nor overflows on long sequences") {
  const GaussianHmm h = tiny_model();
  std::mt19937 rng(3);
  const std::vector<double> x = sample(h, 3000, rng);
  const double ll = log_likelihood(h, x.data(), 2, 3000, EndRule::kAnyState);
  CHECK(std::isfinite(ll));
  CHECK(ll < -3000.0 * 0.5);  // each frame costs at least half a nat with these variances
  // A frame no state can explain (far away) still gives a finite, very low likelihood, not NaN.
  std::vector<double> far = {1e3, -1e3};
  CHECK(std::isfinite(log_likelihood(h, far.data(), 2, 1, EndRule::kAnyState)));
}

TEST_CASE("validate refuses a model that is not a left-to-right HMM") {
  GaussianHmm h = tiny_model();
  h.a(2, 0) = 0.5;
  h.a(2, 2) = 0.5;
  CHECK(validate(h) == Status::kInvalidArgument);
  h = tiny_model();
  h.a(0, 0) = 0.9;
  CHECK(validate(h) == Status::kNotNormalised);
  h = tiny_model();
  h.var(1, 1) = 0;
  CHECK(validate(h) == Status::kInvalidArgument);
  h.states = 40;
  CHECK(validate(h) == Status::kCapacityExceeded);
}

TEST_CASE("Baum-Welch never decreases the likelihood and recovers the generating model") {
  // Ten frames a state on average, as the k-means initialisation assumes (equal parts in time).
  GaussianHmm truth = tiny_model();
  truth.a(0, 0) = 0.9; truth.a(0, 1) = 0.1;
  truth.a(1, 1) = 0.9; truth.a(1, 2) = 0.1;
  std::mt19937 rng(11);
  std::vector<FeatureSequence> data;
  for (int k = 0; k < 40; ++k) {
    FeatureSequence s;
    s.frames = 30;
    s.values = sample(truth, s.frames, rng);
    data.push_back(s);
  }
  TrainingOptions o;
  o.states = 3;
  o.max_iterations = 40;
  o.tolerance = 0;  // run every iteration
  o.end = EndRule::kAnyState;
  GaussianHmm h;
  REQUIRE(kmeans_initialise(data, 2, o, h) == Status::kOk);
  double previous = -INFINITY;
  for (int it = 0; it < 25; ++it) {
    double ll = 0;
    REQUIRE(baum_welch_step(data, o, h, ll) == Status::kOk);
    CHECK(ll >= previous - 1e-7 * std::fabs(ll));
    previous = ll;
  }
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t d = 0; d < 2; ++d) CHECK(std::fabs(h.mu(s, d) - truth.mu(s, d)) < 0.15);
  }
  CHECK(std::fabs(h.a(1, 1) - truth.a(1, 1)) < 0.05);
  // The trained model explains held-out data from the truth nearly as well as the truth does.
  const std::vector<double> x = sample(truth, 300, rng);
  const double ll_truth = log_likelihood(truth, x.data(), 2, 300, EndRule::kAnyState);
  const double ll_trained = log_likelihood(h, x.data(), 2, 300, EndRule::kAnyState);
  CHECK(ll_trained > ll_truth - 0.05 * std::fabs(ll_truth));
}

TEST_CASE("training refuses sequences it cannot use") {
  TrainingOptions o;
  o.states = 4;
  GaussianHmm h;
  CHECK(kmeans_initialise({}, 2, o, h) == Status::kInvalidArgument);
  FeatureSequence shortseq{{0, 0, 1, 1}, 2};
  CHECK(kmeans_initialise({shortseq}, 2, o, h) == Status::kInvalidArgument);
  FeatureSequence nan_seq{std::vector<double>(10, 0.0), 5};
  nan_seq.values[3] = NAN;
  CHECK(kmeans_initialise({nan_seq}, 2, o, h) == Status::kInvalidArgument);
}

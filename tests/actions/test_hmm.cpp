// The scaled forward algorithm against brute-force enumeration of every state path; Baum-Welch against its
// own guarantee (the likelihood never decreases) and against the model that generated the data.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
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

// sum_m w_m prod_d N(x_d; mu_md, var_md), straight from the definition in plain probabilities.
double mixture_density(const GaussianHmm& h, std::size_t state, const double* x) {
  double sum = 0;
  for (std::size_t m = 0; m < h.mixtures; ++m) {
    double b = 1;
    for (std::size_t d = 0; d < h.dims; ++d) {
      const double v = h.var(state, d, m), r = x[d] - h.mu(state, d, m);
      b *= std::exp(-0.5 * r * r / v) / std::sqrt(2 * M_PI * v);
    }
    sum += h.w(state, m) * b;
  }
  return sum;
}

// tiny_model() with two Gaussians in every state: the first as before, the second shifted.
GaussianHmm tiny_mixture_model() {
  GaussianHmm h = tiny_model();
  h.mixtures = 2;
  const double w0[3] = {0.3, 0.5, 0.8};
  for (std::size_t s = 0; s < 3; ++s) {
    h.w(s, 0) = w0[s];
    h.w(s, 1) = 1 - w0[s];
    for (std::size_t d = 0; d < 2; ++d) {
      h.mu(s, d, 1) = h.mu(s, d) + (d == 0 ? 1.5 : -1.0);
      h.var(s, d, 1) = 0.2 + 0.1 * static_cast<double>(s + d);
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
      p *= mixture_density(h, s[t], &x[t * h.dims]);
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

// 25 Baum-Welch iterations from `h`: the likelihood never decreases (EM's guarantee, up to rounding).
void check_monotone_training(const std::vector<FeatureSequence>& data, const TrainingOptions& o, GaussianHmm& h) {
  double previous = -INFINITY;
  for (int it = 0; it < 25; ++it) {
    double ll = 0;
    REQUIRE(baum_welch_step(data, o, h, ll) == Status::kOk);
    CHECK(ll >= previous - 1e-7 * std::fabs(ll));
    previous = ll;
  }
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

TEST_CASE("a mixture's emission is the weighted sum of its Gaussians, and with mixtures the forward algorithm equals enumeration") {
  const GaussianHmm h = tiny_mixture_model();
  REQUIRE(validate(h) == Status::kOk);
  // By hand: state 0 at x = (0.5, 0.5), 0.3 N(0.5; 0, 0.5) N(0.5; 1, 1) + 0.7 N(0.5; 1.5, 0.2) N(0.5; 0, 0.3).
  auto n = [](double x, double mu, double v) { return std::exp(-0.5 * (x - mu) * (x - mu) / v) / std::sqrt(2 * M_PI * v); };
  const double x[2] = {0.5, 0.5};
  const double hand = 0.3 * n(0.5, 0, 0.5) * n(0.5, 1, 1) + 0.7 * n(0.5, 1.5, 0.2) * n(0.5, 0, 0.3);
  CHECK(h.log_emission(0, x) == doctest::Approx(std::log(hand)).epsilon(1e-12));
  // The recogniser's and the spotter's table gives the same for every state of a mixture model and of a
  // one-Gaussian model set side by side; one Gaussian is exactly log_component.
  const GaussianHmm models[2] = {h, tiny_model()};
  auto table = std::make_unique<EmissionTable>();
  REQUIRE(table->configure(models, 2) == Status::kOk);
  REQUIRE(table->states() == 6);
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 2);
  for (int trial = 0; trial < 20; ++trial) {
    const double y[2] = {g(rng), g(rng)};
    double out[6];
    table->log_emissions(y, out);
    for (std::size_t k = 0; k < 6; ++k) {
      const GaussianHmm& m = models[k / 3];
      CHECK(out[k] == doctest::Approx(std::log(mixture_density(m, k % 3, y))).epsilon(1e-10));
    }
    CHECK(models[1].log_emission(1, y) == models[1].log_component(1, 0, y));
  }
  for (int trial = 0; trial < 5; ++trial) {
    const std::size_t T = 6;
    const std::vector<double> xs = sample(tiny_model(), T, rng);
    CHECK(log_likelihood(h, xs.data(), 2, T, EndRule::kAnyState) ==
          doctest::Approx(std::log(brute_force_likelihood(h, xs, T, false))).epsilon(1e-10));
    CHECK(log_likelihood(h, xs.data(), 2, T, EndRule::kFinalState) ==
          doctest::Approx(std::log(brute_force_likelihood(h, xs, T, true))).epsilon(1e-10));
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
  h = tiny_mixture_model();
  h.w(1, 1) = 0.6;  // 0.5 + 0.6
  CHECK(validate(h) == Status::kNotNormalised);
  h = tiny_mixture_model();
  h.var(2, 0, 1) = -1;
  CHECK(validate(h) == Status::kInvalidArgument);
  h = tiny_mixture_model();
  h.mixtures = 5;
  CHECK(validate(h) == Status::kCapacityExceeded);
}

TEST_CASE("Baum-Welch with two Gaussians per state never decreases the likelihood and recovers both") {
  // One state whose frames come from 0.3 N((-2, 0), diag(0.3, 0.4)) + 0.7 N((2, 1), diag(0.5, 0.2)).
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  std::vector<FeatureSequence> data;
  for (int k = 0; k < 40; ++k) {
    FeatureSequence s;
    s.frames = 30;
    for (std::size_t t = 0; t < s.frames; ++t) {
      const bool first = u(rng) < 0.3;
      s.values.push_back(first ? -2 + std::sqrt(0.3) * n(rng) : 2 + std::sqrt(0.5) * n(rng));
      s.values.push_back(first ? 0 + std::sqrt(0.4) * n(rng) : 1 + std::sqrt(0.2) * n(rng));
    }
    data.push_back(s);
  }
  TrainingOptions o;
  o.states = 1;
  o.mixtures = 2;
  o.tolerance = 0;
  o.end = EndRule::kAnyState;
  GaussianHmm h;
  REQUIRE(kmeans_initialise(data, 2, o, h) == Status::kOk);
  CHECK(h.mixtures == 2);
  check_monotone_training(data, o, h);
  const std::size_t lo = h.mu(0, 0, 0) < h.mu(0, 0, 1) ? 0 : 1, hi = 1 - lo;
  CHECK(h.w(0, lo) == doctest::Approx(0.3).epsilon(0.1));
  CHECK(std::fabs(h.mu(0, 0, lo) + 2) < 0.15);
  CHECK(std::fabs(h.mu(0, 1, lo) - 0) < 0.15);
  CHECK(std::fabs(h.mu(0, 0, hi) - 2) < 0.15);
  CHECK(std::fabs(h.mu(0, 1, hi) - 1) < 0.15);
  CHECK(h.var(0, 0, lo) == doctest::Approx(0.3).epsilon(0.25));
  CHECK(h.var(0, 1, hi) == doctest::Approx(0.2).epsilon(0.25));
  // One Gaussian explains the same frames worse.
  TrainingOptions one = o;
  one.mixtures = 1;
  GaussianHmm g;
  REQUIRE(train_gesture_hmm(data, 2, one, g) == Status::kOk);
  double ll_one = 0, ll_two = 0;
  for (const auto& s : data) {
    ll_one += log_likelihood(g, s.values.data(), 2, s.frames, EndRule::kAnyState);
    ll_two += log_likelihood(h, s.values.data(), 2, s.frames, EndRule::kAnyState);
  }
  CHECK(ll_two > ll_one + 100);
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
  check_monotone_training(data, o, h);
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

TEST_CASE("a state with fewer frames than Gaussians starts its spare components at its centroid, not at 0") {
  // Two frames around (10, -10) for four components: the two seed parts without a frame must not sit at the
  // origin, 14 standard deviations from every frame.
  const std::vector<FeatureSequence> data = {{{10.0, -10.0}, 1}, {{10.5, -9.5}, 1}};
  TrainingOptions o;
  o.states = 1;
  o.mixtures = 4;
  GaussianHmm h;
  REQUIRE(kmeans_initialise(data, 2, o, h) == Status::kOk);
  for (std::size_t m = 0; m < 4; ++m) {
    CHECK(h.mu(0, 0, m) >= 10.0);
    CHECK(h.mu(0, 0, m) <= 10.5);
    CHECK(h.mu(0, 1, m) >= -10.0);
    CHECK(h.mu(0, 1, m) <= -9.5);
  }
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

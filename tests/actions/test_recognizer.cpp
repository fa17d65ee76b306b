// The sliding-window recogniser: a sampled gesture is recognised with its n-best list, a motion that is no
// gesture is rejected by the threshold model, missing frames give low confidence.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "tests/actions/synthetic_gestures.hpp"
#include "algo/actions/recognizer.hpp"

using namespace taskrec::actions;
using taskrec::Status;

namespace {

constexpr std::size_t kDims = kMotionFeatures;

GaussianHmm gesture(std::size_t g) { return taskrec::testing::synthetic_gesture(g); }

MotionFeatures frame_of(const GaussianHmm& h, std::size_t s, std::mt19937& rng) {
  return taskrec::testing::sample_frame(h, s, rng);
}

}  // namespace

TEST_CASE("the recogniser finds the gesture in its window and lists the others below it") {
  std::vector<GaussianHmm> models = {gesture(0), gesture(3), gesture(6)};
  auto r = std::make_unique<GestureRecognizer>();
  REQUIRE(r->configure(models.data(), models.size(), 32) == Status::kOk);
  std::mt19937 rng(5);
  for (std::size_t truth = 0; truth < 3; ++truth) {
    r->reset();
    Recognition out;
    for (std::size_t t = 0; t < 32; ++t) out = r->push(frame_of(models[truth], t / 8, rng));
    REQUIRE(out.state == RecognitionState::kGesture);
    CHECK(out.best == static_cast<int>(truth));
    CHECK(out.confidence > 0.9);
    REQUIRE(out.count == 3);
    CHECK(out.nbest[0].p >= out.nbest[1].p);
    CHECK(out.nbest[1].p >= out.nbest[2].p);
    double sum = out.p_no_gesture;
    for (std::size_t k = 0; k < out.count; ++k) sum += out.nbest[k].p;
    CHECK(sum == doctest::Approx(1.0));
  }
}

TEST_CASE("fragments of gestures in a wrong order are rejected by the threshold model") {
  std::vector<GaussianHmm> models = {gesture(0), gesture(3), gesture(6)};
  auto r = std::make_unique<GestureRecognizer>();
  REQUIRE(r->configure(models.data(), models.size(), 32) == Status::kOk);
  std::mt19937 rng(9);
  Recognition out;
  // States of different gestures, backwards and jumping: no left-to-right model explains it.
  const std::size_t order[8][2] = {{2, 3}, {0, 1}, {1, 2}, {0, 0}, {2, 1}, {1, 3}, {0, 2}, {2, 0}};
  for (std::size_t t = 0; t < 32; ++t) out = r->push(frame_of(models[order[t / 4][0]], order[t / 4][1], rng));
  CHECK(out.state == RecognitionState::kRejected);
  CHECK(out.best == -1);
  CHECK(out.p_no_gesture > 0.5);
}

TEST_CASE("missing frames give low confidence instead of a gesture") {
  std::vector<GaussianHmm> models = {gesture(0), gesture(3)};
  auto r = std::make_unique<GestureRecognizer>();
  REQUIRE(r->configure(models.data(), models.size(), 20) == Status::kOk);
  std::mt19937 rng(1);
  Recognition out;
  for (std::size_t t = 0; t < 19; ++t) {
    out = r->push(frame_of(models[0], t / 5, rng));
    CHECK(out.state == RecognitionState::kFilling);
  }
  // A joint vanishes for 5 of the 20 frames (25 % > 20 %).
  for (std::size_t t = 0; t < 5; ++t) {
    MotionFeatures gone;
    gone.status = FeatureStatus::kMissingJoint;
    out = r->push(gone);
  }
  CHECK(out.state == RecognitionState::kLowConfidence);
  CHECK(out.best == -1);
  CHECK(out.confidence == 0);
  CHECK(out.missing_frames == 5);
}

TEST_CASE("configure refuses too many or inconsistent models") {
  auto r = std::make_unique<GestureRecognizer>();
  std::vector<GaussianHmm> models(taskrec::capacity::kMaxGestures + 1, gesture(0));
  CHECK(r->configure(models.data(), models.size(), 10) == Status::kCapacityExceeded);
  CHECK(r->configure(models.data(), 2, taskrec::capacity::kMaxWindowFrames + 1) == Status::kCapacityExceeded);
  models[1].dims = 3;
  CHECK(r->configure(models.data(), 2, 10) == Status::kInvalidArgument);
}

namespace {

// Gesture g with a second Gaussian in every state (weights 0.6 / 0.4, the means shifted by 0.5 and the
// variances doubled): the recogniser must give the same as the forward algorithm with mixture emissions.
GaussianHmm mixture_gesture(std::size_t g) {
  GaussianHmm h = gesture(g);
  h.mixtures = 2;
  for (std::size_t s = 0; s < h.states; ++s) {
    h.w(s, 0) = 0.6;
    h.w(s, 1) = 0.4;
    for (std::size_t d = 0; d < h.dims; ++d) {
      h.mu(s, d, 1) = h.mu(s, d) + 0.5;
      h.var(s, d, 1) = 2 * h.var(s, d);
    }
  }
  return h;
}

void check_window_against_forward(const std::vector<GaussianHmm>& models) {
  auto r = std::make_unique<GestureRecognizer>();
  const std::size_t W = 24;
  REQUIRE(r->configure(models.data(), models.size(), W) == Status::kOk);
  std::mt19937 rng(21);
  std::vector<double> frames;
  Recognition out;
  // 2W + 5 frames: the ring buffer has wrapped around.
  for (std::size_t t = 0; t < 2 * W + 5; ++t) {
    const MotionFeatures f = frame_of(models[(t / 12) % 3], (t % 12) / 3, rng);
    frames.insert(frames.end(), f.value.begin(), f.value.begin() + kDims);
    out = r->push(f);
  }
  REQUIRE(out.count == 3);
  const double* last = frames.data() + (frames.size() / kDims - W) * kDims;
  for (std::size_t k = 0; k < out.count; ++k) {
    const GaussianHmm& h = models[out.nbest[k].gesture];
    CHECK(out.nbest[k].log_likelihood == doctest::Approx(log_likelihood(h, last, kDims, W, EndRule::kAnyState)).epsilon(1e-9));
  }
}

}  // namespace

TEST_CASE("the window's log-likelihoods equal the forward algorithm of hmm.hpp on the same frames") {
  check_window_against_forward({gesture(0), gesture(3), gesture(6)});
  // The same with Gaussian mixtures, one model of the set with a single Gaussian.
  check_window_against_forward({mixture_gesture(0), gesture(3), mixture_gesture(6)});
}

TEST_CASE("the threshold model's likelihood equals brute-force enumeration of its ergodic state paths") {
  // Two gestures of two states: the threshold model has 4 states, pi uniform, a_jj kept, (1 - a_jj) / 3 to
  // each other state. Its likelihood follows from the posteriors: ll_thr = ll_g + log(p_no / p_g).
  std::vector<GaussianHmm> models = {make_left_to_right(2, kDims, 3.0), make_left_to_right(2, kDims, 5.0)};
  for (std::size_t g = 0; g < 2; ++g) {
    for (std::size_t s = 0; s < 2; ++s) {
      for (std::size_t d = 0; d < kDims; ++d) {
        models[g].mu(s, d) = 0.3 * static_cast<double>((g * 2 + s + d) % 3);
        models[g].var(s, d) = 0.5 + 0.1 * static_cast<double>(s + g);
      }
    }
  }
  auto r = std::make_unique<GestureRecognizer>();
  const std::size_t W = 4;
  REQUIRE(r->configure(models.data(), models.size(), W) == Status::kOk);
  std::mt19937 rng(4);
  std::vector<MotionFeatures> frames;
  Recognition out;
  for (std::size_t t = 0; t < W; ++t) {
    frames.push_back(frame_of(models[t % 2], t / 2, rng));
    out = r->push(frames.back());
  }
  REQUIRE(out.count == 2);
  const double ll_thr = out.nbest[0].log_likelihood + std::log(out.p_no_gesture / out.nbest[0].p);
  // Brute force over 4^4 paths.
  const GaussianHmm* state_model[4] = {&models[0], &models[0], &models[1], &models[1]};
  const std::size_t state_index[4] = {0, 1, 0, 1};
  double total = 0;
  for (std::size_t code = 0; code < 256; ++code) {
    std::size_t s[4] = {code % 4, (code / 4) % 4, (code / 16) % 4, code / 64};
    double p = 0.25;
    for (std::size_t t = 0; t < W; ++t) {
      if (t > 0) {
        const double self = state_model[s[t - 1]]->a(state_index[s[t - 1]], state_index[s[t - 1]]);
        p *= s[t] == s[t - 1] ? self : (1 - self) / 3;
      }
      p *= std::exp(state_model[s[t]]->log_emission(state_index[s[t]], frames[t].value.data()));
    }
    total += p;
  }
  CHECK(ll_thr == doctest::Approx(std::log(total)).epsilon(1e-9));
}

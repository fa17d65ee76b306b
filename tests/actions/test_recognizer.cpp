// The sliding-window recogniser: a sampled gesture is recognised with its n-best list, a motion that is no
// gesture is rejected by the threshold model, missing frames give low confidence.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "algo/actions/recognizer.hpp"

using namespace taskrec::actions;
using taskrec::Status;

namespace {

constexpr std::size_t kDims = kMotionFeatures;

// Gesture g: 4 states, each raising a different pair of features.
GaussianHmm gesture(std::size_t g) {
  GaussianHmm h = make_left_to_right(4, kDims, 8.0);
  for (std::size_t s = 0; s < 4; ++s) {
    for (std::size_t d = 0; d < kDims; ++d) {
      h.mu(s, d) = ((d + g + s) % kDims < 2) ? 1.0 : 0.0;
      h.var(s, d) = 0.05;
    }
  }
  return h;
}

MotionFeatures frame_of(const GaussianHmm& h, std::size_t s, std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  MotionFeatures f;
  f.status = FeatureStatus::kOk;
  for (std::size_t d = 0; d < kDims; ++d) f.value[d] = h.mu(s, d) + std::sqrt(h.var(s, d)) * n(rng);
  return f;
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

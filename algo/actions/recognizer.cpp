#include "algo/actions/recognizer.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::actions {

Status GestureRecognizer::configure(const GaussianHmm* models, std::size_t count, std::size_t window) {
  count_ = 0;
  if (count == 0 || window == 0 || models == nullptr) return Status::kInvalidArgument;
  if (count > capacity::kMaxGestures || window > capacity::kMaxWindowFrames) return Status::kCapacityExceeded;
  std::size_t total = 0;
  for (std::size_t g = 0; g < count; ++g) {
    const Status s = validate(models[g]);
    if (s != Status::kOk) return s;
    if (models[g].dims != models[0].dims) return Status::kInvalidArgument;
    total += models[g].states;
  }
  if (total > capacity::kMaxThresholdStates) return Status::kCapacityExceeded;
  total_states_ = 0;
  for (std::size_t g = 0; g < count; ++g) {
    models_[g] = models[g];
    offset_[g] = total_states_;
    for (std::size_t j = 0; j < models[g].states; ++j) self_[total_states_ + j] = models[g].a(j, j);
    total_states_ += models[g].states;
  }
  count_ = count;
  window_ = window;
  reset();
  return Status::kOk;
}

void GestureRecognizer::reset() {
  head_ = 0;
  filled_ = 0;
  result_ = Recognition{};
}

double GestureRecognizer::cached(std::size_t age_from_oldest, std::size_t state) const {
  const std::size_t oldest = (head_ + window_ - filled_) % window_;
  return log_b_[(oldest + age_from_oldest) % window_][state];
}

double GestureRecognizer::threshold_log_likelihood(std::size_t n) const {
  // alpha'_j = b_j (a_jj alpha_j + sum_{i != j} alpha_i (1 - a_ii) / (N - 1)), O(N) per frame through the
  // sum over all i. With one state only it stays in it.
  const std::size_t N = total_states_;
  std::array<double, capacity::kMaxThresholdStates> alpha{};
  const double leave = N > 1 ? 1.0 / static_cast<double>(N - 1) : 0.0;
  double log_likelihood = 0;
  for (std::size_t t = 0; t < n; ++t) {
    double m = -INFINITY;
    for (std::size_t j = 0; j < N; ++j) m = std::max(m, cached(t, j));
    if (!std::isfinite(m)) return -INFINITY;
    double out = 0;
    if (t > 0) {
      for (std::size_t i = 0; i < N; ++i) out += alpha[i] * (1 - self_[i]);
    }
    double c = 0;
    for (std::size_t j = 0; j < N; ++j) {
      const double pre = t == 0 ? 1.0 / static_cast<double>(N)
                                : (N > 1 ? self_[j] * alpha[j] + (out - alpha[j] * (1 - self_[j])) * leave
                                         : alpha[j]);
      alpha[j] = pre * std::exp(cached(t, j) - m);
      c += alpha[j];
    }
    if (!(c > 0)) return -INFINITY;
    for (std::size_t j = 0; j < N; ++j) alpha[j] /= c;
    log_likelihood += std::log(c) + m;
  }
  return log_likelihood;
}

const Recognition& GestureRecognizer::push(const MotionFeatures& features) {
  result_ = Recognition{};
  if (count_ == 0) return result_;
  auto& slot = log_b_[head_];
  const bool missing = !features.ok();
  missing_[head_] = missing;
  for (std::size_t g = 0; g < count_; ++g) {
    for (std::size_t j = 0; j < models_[g].states; ++j) {
      slot[offset_[g] + j] = missing ? 0.0 : models_[g].log_emission(j, features.value.data());
    }
  }
  head_ = (head_ + 1) % window_;
  if (filled_ < window_) ++filled_;
  std::size_t missing_count = 0;
  for (std::size_t k = 0; k < filled_; ++k) missing_count += missing_[k] ? 1 : 0;
  result_.missing_frames = missing_count;
  if (filled_ < window_) return result_;  // kFilling
  if (static_cast<double>(missing_count) > kMaxMissingShare * static_cast<double>(window_)) {
    result_.state = RecognitionState::kLowConfidence;
    return result_;
  }
  // Log-likelihoods of every gesture (any end state: the window may cut a gesture) and of the threshold.
  std::array<double, capacity::kMaxGestures + 1> ll{};
  for (std::size_t g = 0; g < count_; ++g) {
    const std::size_t off = offset_[g];
    ll[g] = forward_log_likelihood(models_[g], filled_, EndRule::kAnyState,
                                   [&](std::size_t t, std::size_t j) { return cached(t, off + j); });
  }
  ll[count_] = threshold_log_likelihood(filled_);
  double m = -INFINITY;
  for (std::size_t g = 0; g <= count_; ++g) m = std::max(m, ll[g]);
  if (!std::isfinite(m)) {
    result_.state = RecognitionState::kLowConfidence;
    return result_;
  }
  double z = 0;
  for (std::size_t g = 0; g <= count_; ++g) z += std::exp(ll[g] - m);
  for (std::size_t g = 0; g < count_; ++g) {
    result_.nbest[g] = {static_cast<std::uint8_t>(g), std::exp(ll[g] - m) / z, ll[g]};
  }
  result_.count = count_;
  result_.p_no_gesture = std::exp(ll[count_] - m) / z;
  std::sort(result_.nbest.begin(), result_.nbest.begin() + static_cast<std::ptrdiff_t>(count_),
            [](const GestureScore& a, const GestureScore& b) { return a.p > b.p; });
  if (result_.nbest[0].p > result_.p_no_gesture) {
    result_.state = RecognitionState::kGesture;
    result_.best = result_.nbest[0].gesture;
    result_.confidence = result_.nbest[0].p;
  } else {
    result_.state = RecognitionState::kRejected;
  }
  return result_;
}

}  // namespace taskrec::actions

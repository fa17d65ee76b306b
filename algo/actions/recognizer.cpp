#include "algo/actions/recognizer.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::actions {

Status GestureRecognizer::configure(const GaussianHmm* models, std::size_t count, std::size_t window) {
  count_ = 0;
  if (count == 0 || window == 0 || models == nullptr) return Status::kInvalidArgument;
  if (count > capacity::kMaxGestures || window > capacity::kMaxWindowFrames) return Status::kCapacityExceeded;
  const Status valid = validate_model_set(models, count);
  if (valid != Status::kOk) return valid;
  total_states_ = 0;
  for (std::size_t g = 0; g < count; ++g) {
    models_[g] = models[g];
    offset_[g] = total_states_;
    for (std::size_t j = 0; j < models[g].states; ++j) {
      const std::size_t k = total_states_ + j;
      self_[k] = models[g].a(j, j);
    }
    total_states_ += models[g].states;
  }
  if (const Status s = emissions_.configure(models, count); s != Status::kOk) return s;
  count_ = count;
  window_ = window;
  reset();
  return Status::kOk;
}

Status GestureRecognizer::set_calibration(double threshold_bias, double temperature) {
  if (!std::isfinite(threshold_bias) || !std::isfinite(temperature) || temperature < 0) return Status::kInvalidArgument;
  threshold_bias_ = threshold_bias;
  temperature_ = temperature;
  return Status::kOk;
}

void GestureRecognizer::reset() {
  head_ = 0;
  filled_ = 0;
  result_ = Recognition{};
}

namespace {

// Running product of the forward normalisers as mantissa and binary exponent: no log per frame.
struct ScaleProduct {
  double mantissa = 1;
  long long exponent = 0;
  void times(double c) {
    int e = 0;
    mantissa = std::frexp(mantissa * c, &e);
    exponent += e;
  }
  double log() const { return std::log(mantissa) + static_cast<double>(exponent) * 0.6931471805599453; }
};

}  // namespace

double GestureRecognizer::gesture_log_likelihood(std::size_t g) const {
  // The scaled forward algorithm of hmm.hpp (left-to-right, start in state 0, any end state) on the cache.
  const GaussianHmm& h = models_[g];
  const std::size_t N = h.states;
  const std::size_t off = offset_[g];
  std::array<double, capacity::kMaxHmmStates> alpha{};
  std::array<double, capacity::kMaxHmmStates> stay{};
  std::array<double, capacity::kMaxHmmStates> move{};
  for (std::size_t j = 0; j < N; ++j) {
    stay[j] = h.a(j, j);
    move[j] = j + 1 < N ? h.a(j, j + 1) : 0.0;
  }
  // The previous frame's normaliser is applied while computing this frame (one pass per frame): alpha holds
  // the unnormalised forward variables of the previous frame and `inv` 1 / their sum.
  ScaleProduct scale;
  double shifts = 0;
  double inv = 1;
  for (std::size_t t = 0; t < window_; ++t) {
    const std::size_t k = slot(t);
    const double* e = emission_[k].data() + off;
    double c = 0;
    if (t == 0) {
      for (std::size_t j = 0; j < N; ++j) {
        alpha[j] = h.initial[j] * e[j];
        c += alpha[j];
      }
    } else {
      double from_left = 0;
      for (std::size_t j = 0; j < N; ++j) {
        const double a = (alpha[j] * stay[j] + from_left) * inv * e[j];
        from_left = alpha[j] * move[j];
        alpha[j] = a;
        c += a;
      }
    }
    if (!(c > 0)) return -INFINITY;
    inv = 1 / c;
    scale.times(c);
    shifts += shift_[k][g];
  }
  return scale.log() + shifts;
}

double GestureRecognizer::threshold_log_likelihood() const {
  // alpha'_j = b_j (a_jj alpha_j + sum_{i != j} alpha_i (1 - a_ii) / (N - 1)), O(N) per frame through the
  // sum over all i. With one state only it stays in it.
  const std::size_t N = total_states_;
  std::array<double, capacity::kMaxThresholdStates> alpha{};
  const double leave = N > 1 ? 1.0 / static_cast<double>(N - 1) : 0.0;
  // One pass per frame: the normaliser and the mass leaving every state, sum_i alpha_i (1 - a_ii), of the
  // previous frame are gathered while it is computed.
  ScaleProduct scale;
  double shifts = 0;
  double inv = 1;
  double out = 0;
  for (std::size_t t = 0; t < window_; ++t) {
    const std::size_t k = slot(t);
    const double* e = threshold_emission_[k].data();
    double c = 0;
    double next_out = 0;
    for (std::size_t j = 0; j < N; ++j) {
      const double pre = t == 0 ? 1.0 / static_cast<double>(N)
                                : inv * (N > 1 ? self_[j] * alpha[j] + (out - alpha[j] * (1 - self_[j])) * leave
                                               : alpha[j]);
      alpha[j] = pre * e[j];
      c += alpha[j];
      next_out += alpha[j] * (1 - self_[j]);
    }
    if (!(c > 0)) return -INFINITY;
    inv = 1 / c;
    out = next_out;
    scale.times(c);
    shifts += threshold_shift_[k];
  }
  return scale.log() + shifts;
}

const Recognition& GestureRecognizer::push(const MotionFeatures& features) {
  result_ = Recognition{};
  if (count_ == 0) return result_;
  const bool missing = !features.ok();
  missing_[head_] = missing;
  StateRow& e = emission_[head_];
  StateRow& te = threshold_emission_[head_];
  if (missing) {
    // The observation is marginalised: every emission 1.
    for (std::size_t j = 0; j < total_states_; ++j) e[j] = te[j] = 1.0;
    for (std::size_t g = 0; g < count_; ++g) shift_[head_][g] = 0;
    threshold_shift_[head_] = 0;
  } else {
    emissions_.log_emissions(features.value.data(), e.data());
    double all = -INFINITY;
    for (std::size_t g = 0; g < count_; ++g) {
      double m = -INFINITY;
      for (std::size_t j = 0; j < models_[g].states; ++j) m = std::max(m, e[offset_[g] + j]);
      for (std::size_t j = 0; j < models_[g].states; ++j) e[offset_[g] + j] = std::exp(e[offset_[g] + j] - m);
      shift_[head_][g] = m;
      all = std::max(all, m);
    }
    for (std::size_t g = 0; g < count_; ++g) {
      const double r = std::exp(shift_[head_][g] - all);
      for (std::size_t j = 0; j < models_[g].states; ++j) te[offset_[g] + j] = e[offset_[g] + j] * r;
    }
    threshold_shift_[head_] = all;
  }
  head_ = (head_ + 1) % window_;
  if (filled_ < window_) ++filled_;
  std::size_t missing_count = 0;
  for (std::size_t k = 0; k < filled_; ++k) missing_count += missing_[k] ? 1 : 0;
  result_.missing_frames = missing_count;
  if (filled_ < window_) return result_;  // kFilling
  oldest_ = head_;
  if (static_cast<double>(missing_count) > kMaxMissingShare * static_cast<double>(window_)) {
    result_.state = RecognitionState::kLowConfidence;
    return result_;
  }
  std::array<double, capacity::kMaxGestures + 1> ll{};
  for (std::size_t g = 0; g < count_; ++g) ll[g] = gesture_log_likelihood(g);
  const double observed = static_cast<double>(window_ - missing_count);
  result_.log_likelihood_no_gesture = threshold_log_likelihood();
  ll[count_] = result_.log_likelihood_no_gesture + threshold_bias_ * observed;
  const double beta = temperature_ > 0 ? 1.0 / (temperature_ * std::max(1.0, observed)) : 1.0;
  for (std::size_t g = 0; g <= count_; ++g) ll[g] *= beta;  // the log-likelihoods are reported unscaled below
  double m = -INFINITY;
  for (std::size_t g = 0; g <= count_; ++g) m = std::max(m, ll[g]);
  if (!std::isfinite(m)) {
    result_.state = RecognitionState::kLowConfidence;
    return result_;
  }
  double z = 0;
  for (std::size_t g = 0; g <= count_; ++g) z += std::exp(ll[g] - m);
  for (std::size_t g = 0; g < count_; ++g) {
    result_.nbest[g] = {static_cast<std::uint8_t>(g), std::exp(ll[g] - m) / z, ll[g] / beta};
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

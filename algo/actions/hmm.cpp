#include "algo/actions/hmm.hpp"

namespace taskrec::actions {

Status validate(const GaussianHmm& hmm) {
  if (hmm.states == 0 || hmm.dims == 0) return Status::kInvalidArgument;
  if (hmm.states > capacity::kMaxHmmStates || hmm.dims > capacity::kMaxFeatureDims) {
    return Status::kCapacityExceeded;
  }
  constexpr double kTolerance = 1e-6;
  double sum0 = 0;
  for (std::size_t i = 0; i < hmm.states; ++i) {
    if (!(hmm.initial[i] >= 0)) return Status::kInvalidArgument;
    sum0 += hmm.initial[i];
    double row = 0;
    for (std::size_t j = 0; j < hmm.states; ++j) {
      const double p = hmm.a(i, j);
      if (!(p >= 0)) return Status::kInvalidArgument;
      if (p > 0 && j != i && j != i + 1) return Status::kInvalidArgument;  // not left-to-right
      row += p;
    }
    if (std::fabs(row - 1) > kTolerance) return Status::kNotNormalised;
    for (std::size_t d = 0; d < hmm.dims; ++d) {
      if (!(hmm.var(i, d) > 0) || !std::isfinite(hmm.var(i, d)) || !std::isfinite(hmm.mu(i, d))) {
        return Status::kInvalidArgument;
      }
    }
  }
  if (std::fabs(sum0 - 1) > kTolerance) return Status::kNotNormalised;
  return Status::kOk;
}

Status validate_model_set(const GaussianHmm* models, std::size_t count) {
  if (models == nullptr || count == 0) return Status::kInvalidArgument;
  if (count > capacity::kMaxGestures) return Status::kCapacityExceeded;
  std::size_t total = 0;
  for (std::size_t g = 0; g < count; ++g) {
    const Status s = validate(models[g]);
    if (s != Status::kOk) return s;
    if (models[g].dims != models[0].dims) return Status::kInvalidArgument;
    total += models[g].states;
  }
  return total > capacity::kMaxThresholdStates ? Status::kCapacityExceeded : Status::kOk;
}

double log_likelihood(const GaussianHmm& hmm, const double* frames, std::size_t stride, std::size_t n,
                      EndRule end) {
  return forward_log_likelihood(hmm, n, end, [&](std::size_t t, std::size_t j) {
    return hmm.log_emission(j, frames + t * stride);
  });
}

GaussianHmm make_left_to_right(std::size_t states, std::size_t dims, double frames_per_state) {
  GaussianHmm h;
  h.states = states;
  h.dims = dims;
  if (states == 0 || states > capacity::kMaxHmmStates || dims > capacity::kMaxFeatureDims) return h;
  const double stay = frames_per_state > 1 ? 1 - 1 / frames_per_state : 0.5;
  h.initial[0] = 1;
  for (std::size_t i = 0; i < states; ++i) {
    if (i + 1 < states) {
      h.a(i, i) = stay;
      h.a(i, i + 1) = 1 - stay;
    } else {
      h.a(i, i) = 1;
    }
    for (std::size_t d = 0; d < dims; ++d) h.var(i, d) = 1;
  }
  return h;
}

}  // namespace taskrec::actions

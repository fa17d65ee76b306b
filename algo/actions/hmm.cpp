#include "algo/actions/hmm.hpp"

namespace taskrec::actions {

Status validate(const GaussianHmm& hmm) {
  if (hmm.states == 0 || hmm.dims == 0) return Status::kInvalidArgument;
  if (hmm.mixtures == 0) return Status::kInvalidArgument;
  if (hmm.states > capacity::kMaxHmmStates || hmm.dims > capacity::kMaxFeatureDims ||
      hmm.mixtures > capacity::kMaxMixtures) {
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
    double weights = 0;
    for (std::size_t m = 0; m < hmm.mixtures; ++m) {
      if (!(hmm.w(i, m) >= 0) || !std::isfinite(hmm.w(i, m))) return Status::kInvalidArgument;
      weights += hmm.w(i, m);
      for (std::size_t d = 0; d < hmm.dims; ++d) {
        if (!(hmm.var(i, d, m) > 0) || !std::isfinite(hmm.var(i, d, m)) || !std::isfinite(hmm.mu(i, d, m))) {
          return Status::kInvalidArgument;
        }
      }
    }
    if (std::fabs(weights - 1) > kTolerance) return Status::kNotNormalised;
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

Status EmissionTable::configure(const GaussianHmm* models, std::size_t count) {
  states_ = components_ = 0;
  if (const Status s = validate_model_set(models, count); s != Status::kOk) return s;
  dims_ = models[0].dims;
  std::size_t k = 0, c = 0;
  for (std::size_t g = 0; g < count; ++g) {
    const GaussianHmm& h = models[g];
    for (std::size_t j = 0; j < h.states; ++j, ++k) {
      first_[k] = static_cast<std::uint16_t>(c);
      for (std::size_t m = 0; m < h.mixtures; ++m) {
        if (!(h.w(j, m) > 0)) continue;  // a component of weight 0 adds nothing
        // One component: its log density exactly as GaussianHmm::log_emission computes it (no log 1 term).
        log_const_[c] = h.mixtures > 1 ? std::log(h.w(j, m)) : 0.0;
        for (std::size_t d = 0; d < dims_; ++d) {
          log_const_[c] -= 0.5 * (1.8378770664093453 + std::log(h.var(j, d, m)));
          mean_[c][d] = h.mu(j, d, m);
          inv_var_[c][d] = 1 / h.var(j, d, m);
        }
        ++c;
      }
    }
  }
  first_[k] = static_cast<std::uint16_t>(c);
  states_ = k;
  components_ = c;
  return Status::kOk;
}

void EmissionTable::log_emissions(const double* x, double* out) const {
  for (std::size_t k = 0; k < states_; ++k) {
    const std::size_t c0 = first_[k], c1 = first_[k + 1];
    std::array<double, capacity::kMaxMixtures> l{};
    double top = -INFINITY;
    for (std::size_t c = c0; c < c1; ++c) {
      double q = 0;
      for (std::size_t d = 0; d < dims_; ++d) {
        const double r = x[d] - mean_[c][d];
        q += r * r * inv_var_[c][d];
      }
      l[c - c0] = log_const_[c] - 0.5 * q;
      top = std::max(top, l[c - c0]);
    }
    if (c1 - c0 == 1 || !std::isfinite(top)) {
      out[k] = top;
      continue;
    }
    double sum = 0;
    for (std::size_t c = c0; c < c1; ++c) sum += std::exp(l[c - c0] - top);
    out[k] = top + std::log(sum);
  }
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
    for (std::size_t m = 0; m < capacity::kMaxMixtures; ++m) {
      for (std::size_t d = 0; d < dims; ++d) h.var(i, d, m) = 1;
    }
  }
  return h;
}

}  // namespace taskrec::actions

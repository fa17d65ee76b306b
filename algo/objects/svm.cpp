#include "algo/objects/svm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace taskrec::objects {

int couple_pairwise(const float* r, std::size_t k, float* p) {
  // libsvm's multiclass_probability (Wu, Lin and Weng 2004, method 2), in double, on fixed arrays.
  constexpr std::size_t K = capacity::kMaxObjectClasses;
  double Q[K][K];
  double Qp[K];
  double q[K];
  const int max_iter = std::max(100, static_cast<int>(k));
  const double eps = 0.005 / static_cast<double>(k);
  for (std::size_t t = 0; t < k; ++t) {
    q[t] = 1.0 / static_cast<double>(k);
    Q[t][t] = 0;
    for (std::size_t j = 0; j < k; ++j) {
      if (j == t) continue;
      const double rjt = r[j * k + t], rtj = r[t * k + j];
      Q[t][t] += rjt * rjt;
      Q[t][j] = -rjt * rtj;
    }
  }
  int iter = 0;
  for (; iter < max_iter; ++iter) {
    double pQp = 0;
    for (std::size_t t = 0; t < k; ++t) {
      Qp[t] = 0;
      for (std::size_t j = 0; j < k; ++j) Qp[t] += Q[t][j] * q[j];
      pQp += q[t] * Qp[t];
    }
    double max_error = 0;
    for (std::size_t t = 0; t < k; ++t) max_error = std::max(max_error, std::fabs(Qp[t] - pQp));
    if (max_error < eps) break;
    for (std::size_t t = 0; t < k; ++t) {
      if (Q[t][t] <= 0) continue;  // a class no pair says anything about
      const double diff = (-Qp[t] + pQp) / Q[t][t];
      q[t] += diff;
      pQp = (pQp + diff * (diff * Q[t][t] + 2 * Qp[t])) / (1 + diff) / (1 + diff);
      for (std::size_t j = 0; j < k; ++j) {
        Qp[j] = (Qp[j] + diff * Q[t][j]) / (1 + diff);
        q[j] /= (1 + diff);
      }
    }
  }
  double total = 0;
  for (std::size_t t = 0; t < k; ++t) total += q[t];
  for (std::size_t t = 0; t < k; ++t) p[t] = static_cast<float>(q[t] / total);
  return iter;
}

void probabilities_from_decisions(const float* f, const float* a, const float* b, float t, std::size_t k, float* prob) {
  float r[capacity::kMaxObjectClasses * capacity::kMaxObjectClasses] = {};
  std::size_t p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    r[i * k + i] = 0;
    for (std::size_t j = i + 1; j < k; ++j, ++p) {
      const double z = static_cast<double>(a[p]) * f[p] + b[p];
      // 1 / (1 + exp(z)) without overflow; clamped away from 0 and 1 as libsvm does.
      double rij = z >= 0 ? std::exp(-z) / (1.0 + std::exp(-z)) : 1.0 / (1.0 + std::exp(z));
      rij = std::min(std::max(rij, 1e-7), 1.0 - 1e-7);
      r[i * k + j] = static_cast<float>(rij);
      r[j * k + i] = static_cast<float>(1.0 - rij);
    }
  }
  couple_pairwise(r, k, prob);
  if (t == 1.0f) return;
  double total = 0;
  for (std::size_t c = 0; c < k; ++c) total += std::pow(std::max(static_cast<double>(prob[c]), 1e-30), t);
  for (std::size_t c = 0; c < k; ++c)
    prob[c] = static_cast<float>(std::pow(std::max(static_cast<double>(prob[c]), 1e-30), t) / total);
}

Status SvmClassifier::configure(const SvmModel& m) {
  configured_ = false;
  if (m.classes < 2 || m.dims == 0) return Status::kInvalidArgument;
  if (m.classes > capacity::kMaxObjectClasses) return Status::kCapacityExceeded;
  if (m.support.size() % m.dims != 0 || m.support_count() > capacity::kMaxSupportVectors)
    return m.support.size() % m.dims ? Status::kInvalidArgument : Status::kCapacityExceeded;
  const std::size_t pairs = m.pairs();
  if (m.mean.size() != m.dims || m.scale.size() != m.dims || m.rho.size() != pairs || m.platt_a.size() != pairs ||
      m.platt_b.size() != pairs || m.begin.size() != pairs + 1 || m.sv_index.size() != m.alpha.size() ||
      m.begin.front() != 0 || m.begin.back() != m.alpha.size())
    return Status::kInvalidArgument;
  for (std::size_t p = 0; p < pairs; ++p)
    if (m.begin[p] > m.begin[p + 1]) return Status::kInvalidArgument;
  for (std::uint32_t s : m.sv_index)
    if (s >= m.support_count()) return Status::kInvalidArgument;
  if (m.kernel == SvmKernel::kRbf && !(m.gamma > 0)) return Status::kInvalidArgument;
  if (!(m.power > 0.0f && m.power <= 100.0f)) return Status::kInvalidArgument;
  model_ = m;
  z_.assign(m.dims, 0.0f);
  kernel_.assign(m.support_count(), 0.0f);
  configured_ = true;
  return Status::kOk;
}

// The novelty distance clips each standardised coordinate's difference at 3 units: a feature that was
// nearly constant in training (a tiny spread, a huge scale) must not make one odd value of a known object
// look like a stranger, while a stranger differs in many coordinates.
constexpr double kNoveltyClip2 = 3.0 * 3.0;

Status SvmClassifier::decision_values(const float* x, float* f) {
  if (!configured_) return Status::kInvalidArgument;
  const std::size_t d = model_.dims;
  for (std::size_t a = 0; a < d; ++a) z_[a] = (x[a] - model_.mean[a]) * model_.scale[a];
  const std::size_t n = model_.support_count();
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < n; ++s) {
    const float* v = &model_.support[s * d];
    double acc = 0;
    if (model_.kernel == SvmKernel::kLinear) {
      for (std::size_t a = 0; a < d; ++a) acc += static_cast<double>(v[a]) * z_[a];
      kernel_[s] = static_cast<float>(acc);
      if (model_.unknown_distance > 0.0f) {
        double clipped = 0;
        for (std::size_t a = 0; a < d; ++a) {
          const double e = static_cast<double>(v[a]) - z_[a];
          clipped += std::min(e * e, kNoveltyClip2);
        }
        nearest = std::min(nearest, clipped);
      }
    } else {
      double clipped = 0;
      for (std::size_t a = 0; a < d; ++a) {
        const double e = static_cast<double>(v[a]) - z_[a];
        acc += e * e;
        clipped += std::min(e * e, kNoveltyClip2);
      }
      kernel_[s] = static_cast<float>(std::exp(-static_cast<double>(model_.gamma) * acc));
      nearest = std::min(nearest, clipped);
    }
  }
  nearest_ = static_cast<float>(std::sqrt(nearest));
  const std::size_t pairs = model_.pairs();
  for (std::size_t p = 0; p < pairs; ++p) {
    double sum = -static_cast<double>(model_.rho[p]);
    for (std::uint32_t e = model_.begin[p]; e < model_.begin[p + 1]; ++e)
      sum += static_cast<double>(model_.alpha[e]) * kernel_[model_.sv_index[e]];
    f[p] = static_cast<float>(sum);
  }
  return Status::kOk;
}

Status SvmClassifier::classify(const float* x, float* prob, ClassProbability* best, std::size_t n) {
  if (!configured_) return Status::kInvalidArgument;
  float f[capacity::kMaxClassPairs] = {};
  const Status s = decision_values(x, f);
  if (s != Status::kOk) return s;
  const std::size_t k = model_.classes;
  probabilities_from_decisions(f, model_.platt_a.data(), model_.platt_b.data(), model_.power, k, prob);
  n = std::min(n, k);
  for (std::size_t b = 0; b < n; ++b) best[b] = ClassProbability{};
  for (std::size_t c = 0; c < k; ++c) {
    // Insertion into the n best, most probable first (ties: the lower label first).
    std::size_t at = n;
    while (at > 0 && (best[at - 1].label < 0 || best[at - 1].p < prob[c])) --at;
    if (at >= n) continue;
    for (std::size_t b = n - 1; b > at; --b) best[b] = best[b - 1];
    best[at] = ClassProbability{static_cast<int>(c), prob[c]};
  }
  return Status::kOk;
}

}  // namespace taskrec::objects

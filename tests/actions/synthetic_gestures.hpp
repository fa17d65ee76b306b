#pragma once
// Synthetic gesture models for the recogniser's and the spotter's tests: gesture g has 4 states over the
// motion features, state s raising the two features (d + stride g + s) mod D < 2, variance 0.05; an idle
// model (idle = true) keeps every feature at 0.
#include <cmath>
#include <cstddef>
#include <random>

#include "algo/actions/features.hpp"
#include "algo/actions/hmm.hpp"

namespace taskrec::testing {

inline actions::GaussianHmm synthetic_gesture(std::size_t g, std::size_t stride = 1, bool idle = false) {
  constexpr std::size_t kDims = actions::kMotionFeatures;
  actions::GaussianHmm h = actions::make_left_to_right(4, kDims, 8.0);
  for (std::size_t s = 0; s < 4; ++s) {
    for (std::size_t d = 0; d < kDims; ++d) {
      h.mu(s, d) = !idle && ((d + stride * g + s) % kDims < 2) ? 1.0 : 0.0;
      h.var(s, d) = 0.05;
    }
  }
  return h;
}

// One frame drawn from state s of h.
inline actions::MotionFeatures sample_frame(const actions::GaussianHmm& h, std::size_t s, std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  actions::MotionFeatures f;
  f.status = actions::FeatureStatus::kOk;
  for (std::size_t d = 0; d < actions::kMotionFeatures; ++d) f.value[d] = h.mu(s, d) + std::sqrt(h.var(s, d)) * n(rng);
  return f;
}

}  // namespace taskrec::testing

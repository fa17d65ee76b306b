#pragma once
// Evidence for one slice: a likelihood vector over the object labels and one over the action labels.
// A hard label is a one-hot vector, `unknown` is uniform, an n-best list from a classifier is its
// probabilities (labels it did not list get 0). Fixed-size, so a slice's evidence never allocates.
#include <array>
#include <cmath>
#include <cstddef>

#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::dbn {

struct Evidence {
  std::size_t objects = 0;  // the model's object vocabulary size (including `none`)
  std::size_t actions = 0;  // the model's action vocabulary size (including `none`)
  std::array<double, capacity::kMaxObjects> object{};
  std::array<double, capacity::kMaxActions> action{};

  static constexpr long kUnknown = -1;

  void reset(std::size_t n_objects, std::size_t n_actions) {
    objects = n_objects;
    actions = n_actions;
    object.fill(0.0);
    action.fill(0.0);
  }
  // label < 0 means unknown (uniform).
  void set_object(long label) { set(object.data(), objects, label); }
  void set_action(long label) { set(action.data(), actions, label); }

  // The one label with the largest value, or kUnknown when the largest value is shared (uniform).
  static long top(const double* v, std::size_t n) {
    long best = kUnknown;
    double best_v = -1.0;
    bool tie = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (v[k] > best_v) {
        best_v = v[k];
        best = static_cast<long>(k);
        tie = false;
      } else if (v[k] == best_v) {
        tie = true;
      }
    }
    return tie ? kUnknown : best;
  }
  long top_object() const { return top(object.data(), objects); }
  long top_action() const { return top(action.data(), actions); }

  // Finite, non-negative, not all zero, sizes within capacity: what the filter accepts.
  Status check() const {
    if (objects == 0 || actions == 0 || objects > capacity::kMaxObjects || actions > capacity::kMaxActions) {
      return Status::kInvalidArgument;
    }
    return check_vector(object.data(), objects) == Status::kOk ? check_vector(action.data(), actions)
                                                                : Status::kInvalidArgument;
  }

 private:
  static void set(double* v, std::size_t n, long label) {
    for (std::size_t k = 0; k < n; ++k) v[k] = label < 0 ? 1.0 / static_cast<double>(n) : 0.0;
    if (label >= 0 && static_cast<std::size_t>(label) < n) v[label] = 1.0;
  }
  static Status check_vector(const double* v, std::size_t n) {
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(v[k]) || v[k] < 0.0) return Status::kInvalidArgument;
      sum += v[k];
    }
    // A sum that overflows (values near the largest double) would make the update's normaliser infinite.
    return sum > 0.0 && std::isfinite(sum) ? Status::kOk : Status::kInvalidArgument;
  }
};

}  // namespace taskrec::dbn

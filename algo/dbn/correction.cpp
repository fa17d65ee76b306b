#include "algo/dbn/correction.hpp"

#include <algorithm>
#include <array>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

Corrected correct(const TaskModel& m, Channel channel, std::span<const double> predicted, const double* evidence,
                  double floor, double* out) {
  static_assert(capacity::kMaxObjects >= capacity::kMaxActions);
  const bool objects = channel == Channel::kObject;
  const std::size_t labels = objects ? m.objects() : m.actions();
  std::array<double, capacity::kMaxObjects> coefficient{};
  for (std::size_t s = 0; s < m.subtasks() && s < predicted.size(); ++s) {
    coefficient[objects ? m.subtask_object[s] : m.subtask_action[s]] += predicted[s];
  }
  double sum = 0.0;
  for (std::size_t l = 0; l < labels; ++l) {
    coefficient[l] = std::max(coefficient[l], floor) * evidence[l];
    sum += coefficient[l];
  }
  Corrected c;
  if (!(sum > 0.0)) return c;
  for (std::size_t l = 0; l < labels; ++l) {
    const double p = coefficient[l] / sum;
    if (out) out[l] = p;
    if (p > c.p) {
      c.p = p;
      c.label = static_cast<long>(l);
    }
  }
  return c;
}

}  // namespace taskrec::dbn

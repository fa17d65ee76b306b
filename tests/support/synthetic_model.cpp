#include "tests/support/synthetic_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace taskrec::testing {

dbn::TaskModel make_synthetic_model(const SyntheticSpec& spec) {
  const std::size_t T = spec.tasks, S = spec.subtasks;
  if (T == 0 || S < 2 || spec.successors == 0 || spec.successors > S) throw std::invalid_argument("synthetic spec");
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.05, 1.0);
  dbn::TaskModel m;
  for (std::size_t i = 0; i < T; ++i) m.task_names.push_back(std::string("task").append(std::to_string(i)));
  // Labels: enough actions x objects for S - 1 distinct pairs, plus `none` in each vocabulary.
  const std::size_t actions = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(std::sqrt(double(S - 1)))));
  const std::size_t objects = (S - 1 + actions - 1) / actions;
  m.action_names = {"none"};
  m.object_names = {"none"};
  for (std::size_t a = 0; a < actions; ++a) m.action_names.push_back(std::string("a").append(std::to_string(a)));
  for (std::size_t o = 0; o < objects; ++o) m.object_names.push_back(std::string("o").append(std::to_string(o)));
  m.subtask_action = {0};
  m.subtask_object = {0};
  m.nothing = 0;
  for (std::size_t k = 0; k + 1 < S; ++k) {
    m.subtask_action.push_back(static_cast<std::uint16_t>(1 + k % actions));
    m.subtask_object.push_back(static_cast<std::uint16_t>(1 + k / actions));
  }
  auto normalised = [&](std::size_t n, double mass) {
    std::vector<double> v(n);
    for (double& x : v) x = unit(rng);
    const double sum = std::accumulate(v.begin(), v.end(), 0.0);
    for (double& x : v) x *= mass / sum;
    return v;
  };
  m.task_prior = normalised(T, 1.0);
  m.subtask_init.assign(S * T, 0.0);
  for (std::size_t i = 0; i < T; ++i) {
    const auto v = normalised(S, 1.0);
    for (std::size_t s = 0; s < S; ++s) m.subtask_init[s * T + i] = v[s];
  }
  std::vector<dbn::ListedTransition> listed;
  std::vector<std::uint32_t> all(S);
  std::iota(all.begin(), all.end(), 0u);
  for (std::size_t s = 0; s < S; ++s) {
    std::shuffle(all.begin(), all.end(), rng);
    std::vector<std::vector<double>> per_task;
    for (std::size_t i = 0; i < T; ++i) per_task.push_back(normalised(spec.successors, 1.0 - spec.background));
    for (std::size_t k = 0; k < spec.successors; ++k) {
      dbn::ListedTransition l{static_cast<std::uint32_t>(s), all[k], std::vector<double>(T)};
      for (std::size_t i = 0; i < T; ++i) l.mass[i] = per_task[i][k];
      listed.push_back(std::move(l));
    }
  }
  dbn::set_listed_transitions(m, std::move(listed));
  m.task_background.assign(S * T, spec.task_switch / static_cast<double>(T));
  m.task_stay.assign(S * T, 0.0);
  m.task_entry_begin.assign(S + 1, 0);
  std::uniform_int_distribution<std::size_t> pick(0, T - 1);
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    for (std::size_t i = 0; i < T; ++i) {
      const double rest = 1.0 - spec.task_switch;
      const std::size_t j = pick(rng);
      if (spec.listed_switches && T > 1 && j != i) {
        const double share = 0.2 * unit(rng);
        m.task_stay[s2 * T + i] = rest * (1.0 - share);
        m.task_entry_from.push_back(static_cast<std::uint16_t>(i));
        m.task_entry_to.push_back(static_cast<std::uint16_t>(j));
        m.task_entry_value.push_back(rest * share);
      } else {
        m.task_stay[s2 * T + i] = rest;
      }
    }
    m.task_entry_begin[s2 + 1] = static_cast<std::uint32_t>(m.task_entry_from.size());
  }
  m.object_channel = dbn::LabelChannel{m.objects(), spec.confusion, {}};
  m.action_channel = dbn::LabelChannel{m.actions(), spec.confusion, {}};
  std::string detail;
  if (m.validate(&detail) != Status::kOk) throw std::logic_error("synthetic model invalid: " + detail);
  return m;
}

}  // namespace taskrec::testing

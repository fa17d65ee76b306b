// The max-product step of the DBN (the most probable path) and the marginals of a joint.
#include "algo/dbn/transition.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

namespace {

using TaskRow = std::array<double, capacity::kMaxTasks>;

// Whether the model restarts (a restart needs another task to go to).
inline bool restarts(const TaskModel& m) { return m.restart > 0.0 && m.tasks() > 1; }

}  // namespace

void propagate_max(const TaskModel& m, const double* joint, double* out, unsigned* arg) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  // Sparse: every column s2 gets at least the best background term; a listed entry adds to its
  // background, so the best of the listed terms and the best background term is the maximum over all s.
  TaskRow best{};
  std::array<unsigned, capacity::kMaxTasks> best_arg{};
  if (m.storage == Storage::kSparse) {
    best.fill(-1.0);
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t i = 0; i < T; ++i) {
        const double v = joint[s * T + i] * m.subtask_background[s * T + i];
        if (v > best[i]) {
          best[i] = v;
          best_arg[i] = static_cast<unsigned>(s * T + i);
        }
      }
    }
  }
  // A restart into j: the best joint entry of each other task i, times P(j | i); the same for every s2
  // up to the factor P(S_1 = s2 | j).
  const bool restart = restarts(m);
  TaskRow restart_best{};
  std::array<unsigned, capacity::kMaxTasks> restart_arg{};
  if (restart) {
    TaskRow top;
    top.fill(-1.0);
    std::array<unsigned, capacity::kMaxTasks> top_arg{};
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i)
        if (joint[s * T + i] > top[i]) {
          top[i] = joint[s * T + i];
          top_arg[i] = static_cast<unsigned>(s * T + i);
        }
    for (std::size_t j = 0; j < T; ++j) {
      restart_best[j] = -1.0;
      for (std::size_t i = 0; i < T; ++i) {
        const double v = top[i] * m.restart_target(i, j) * m.restart;
        if (i != j && v > restart_best[j]) {
          restart_best[j] = v;
          restart_arg[j] = top_arg[i];
        }
      }
    }
  }
  const double keep = 1.0 - m.restart;
  const double* shape_all = m.subtask_backoff.empty() ? nullptr : m.subtask_backoff.data();
  TaskRow mu;
  std::array<unsigned, capacity::kMaxTasks> mu_arg{};
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    double* o = out + s2 * T;
    unsigned* a = arg + s2 * T;
    // The restart's best path into (s2, j), compared with the best path that stays, below.
    auto finish = [&] {
      if (!restart) return;
      for (std::size_t j = 0; j < T; ++j) {
        const double r = restart_best[j] * m.subtask_init[s2 * T + j];
        o[j] *= keep;
        if (r > o[j]) {
          o[j] = r;
          a[j] = restart_arg[j];
        }
      }
    };
    // mu(i) = max_s joint(s, i) P(s2 | s, i), with its joint index s * T + i.
    if (m.storage == Storage::kDense) {
      std::fill(mu.begin(), mu.begin() + T, -1.0);
      for (std::size_t s = 0; s < S; ++s) {
        const double* p = &m.subtask_dense[(s2 * S + s) * T];
        for (std::size_t i = 0; i < T; ++i) {
          const double v = joint[s * T + i] * p[i];
          if (v > mu[i]) {
            mu[i] = v;
            mu_arg[i] = static_cast<unsigned>(s * T + i);
          }
        }
      }
    } else {
      const double* shape = shape_all ? shape_all + s2 * T : nullptr;
      for (std::size_t i = 0; i < T; ++i) mu[i] = shape ? best[i] * shape[i] : best[i];
      std::copy(best_arg.begin(), best_arg.begin() + T, mu_arg.begin());
      for (std::uint32_t k = m.listed_begin[s2]; k < m.listed_begin[s2 + 1]; ++k) {
        const std::size_t s = m.listed_from[k];
        for (std::size_t i = 0; i < T; ++i) {
          const double q = m.subtask_background[s * T + i] * (shape ? shape[i] : 1.0);
          const double v = joint[s * T + i] * (q + m.listed_value[std::size_t{k} * T + i]);
          if (v > mu[i]) {
            mu[i] = v;
            mu_arg[i] = static_cast<unsigned>(s * T + i);
          }
        }
      }
    }
    // out(s2, j) = max_i mu(i) P(j | i, s2)
    if (m.storage == Storage::kDense) {
      for (std::size_t j = 0; j < T; ++j) {
        o[j] = -1.0;
        for (std::size_t i = 0; i < T; ++i) {
          const double v = mu[i] * m.task_dense[(s2 * T + i) * T + j];
          if (v > o[j]) {
            o[j] = v;
            a[j] = mu_arg[i];
          }
        }
      }
      finish();
      continue;
    }
    const double* u = &m.task_background[s2 * T];
    const double* stay = &m.task_stay[s2 * T];
    double c = -1.0;
    unsigned c_arg = 0;
    for (std::size_t i = 0; i < T; ++i) {
      if (mu[i] * u[i] > c) {
        c = mu[i] * u[i];
        c_arg = mu_arg[i];
      }
    }
    for (std::size_t j = 0; j < T; ++j) {
      const double v = mu[j] * (u[j] + stay[j]);  // staying in j beats every background term into j
      o[j] = v > c ? v : c;
      a[j] = v > c ? mu_arg[j] : c_arg;
    }
    for (std::uint32_t k = m.task_entry_begin[s2]; k < m.task_entry_begin[s2 + 1]; ++k) {
      const std::size_t i = m.task_entry_from[k], j = m.task_entry_to[k];
      const double v = mu[i] * (u[i] + m.task_entry_value[k]);
      if (v > o[j]) {
        o[j] = v;
        a[j] = mu_arg[i];
      }
    }
    finish();
  }
}

void marginals(const TaskModel& m, const double* joint, double* tasks, double* subtasks) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::fill(tasks, tasks + T, 0.0);
  for (std::size_t s = 0; s < S; ++s) {
    double sum = 0.0;
    for (std::size_t i = 0; i < T; ++i) {
      tasks[i] += joint[s * T + i];
      sum += joint[s * T + i];
    }
    subtasks[s] = sum;
  }
}

}  // namespace taskrec::dbn
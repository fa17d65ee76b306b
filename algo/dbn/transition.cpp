#include "algo/dbn/transition.hpp"

#include <algorithm>
#include <array>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

namespace {

// m(s2, i) = sum_s joint(s, i) P(s2 | s, i)  into scratch.
void subtask_step(const TaskModel& m, const double* joint, double* scratch) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  if (m.storage == Storage::kDense) {
    std::fill(scratch, scratch + S * T, 0.0);
    for (std::size_t s = 0; s < S; ++s) {
      const double* b = joint + s * T;
      const double* row = &m.subtask_dense[s * S * T];
      for (std::size_t s2 = 0; s2 < S; ++s2) {
        double* out = scratch + s2 * T;
        const double* p = row + s2 * T;
        for (std::size_t i = 0; i < T; ++i) out[i] += b[i] * p[i];
      }
    }
    return;
  }
  std::array<double, capacity::kMaxTasks> background{};
  for (std::size_t s = 0; s < S; ++s) {
    const double* b = joint + s * T;
    const double* q = &m.subtask_background[s * T];
    for (std::size_t i = 0; i < T; ++i) background[i] += b[i] * q[i];
  }
  for (std::size_t s2 = 0; s2 < S; ++s2) std::copy(background.begin(), background.begin() + T, scratch + s2 * T);
  for (std::size_t s = 0; s < S; ++s) {
    const double* b = joint + s * T;
    for (std::uint32_t k = m.successor_begin[s]; k < m.successor_begin[s + 1]; ++k) {
      double* out = scratch + std::size_t{m.successor[k]} * T;
      const double* v = &m.successor_value[std::size_t{k} * T];
      for (std::size_t i = 0; i < T; ++i) out[i] += b[i] * v[i];
    }
  }
}

}  // namespace

void propagate(const TaskModel& m, const double* joint, double* scratch, double* out) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  subtask_step(m, joint, scratch);
  // out(s2, j) = sum_i scratch(s2, i) P(j | i, s2)
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    const double* mi = scratch + s2 * T;
    double* o = out + s2 * T;
    if (m.storage == Storage::kDense) {
      std::fill(o, o + T, 0.0);
      const double* table = &m.task_dense[s2 * T * T];
      for (std::size_t i = 0; i < T; ++i) {
        const double* row = table + i * T;
        for (std::size_t j = 0; j < T; ++j) o[j] += mi[i] * row[j];
      }
      continue;
    }
    const double* u = &m.task_background[s2 * T];
    double c = 0.0;
    for (std::size_t i = 0; i < T; ++i) c += mi[i] * u[i];
    std::fill(o, o + T, c);
    for (std::uint32_t k = m.task_entry_begin[s2]; k < m.task_entry_begin[s2 + 1]; ++k) {
      o[m.task_entry_to[k]] += mi[m.task_entry_from[k]] * m.task_entry_value[k];
    }
  }
}

void propagate_max(const TaskModel& m, const double* joint, double* scratch, unsigned* scratch_arg, double* out,
                   unsigned* arg) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  // mu(s2, i) = max_s joint(s, i) P(s2 | s, i), argmax s kept as the joint index s * T + i.
  if (m.storage == Storage::kDense) {
    std::fill(scratch, scratch + S * T, -1.0);
    for (std::size_t s = 0; s < S; ++s) {
      const double* b = joint + s * T;
      for (std::size_t s2 = 0; s2 < S; ++s2) {
        const double* p = &m.subtask_dense[(s * S + s2) * T];
        for (std::size_t i = 0; i < T; ++i) {
          const double v = b[i] * p[i];
          if (v > scratch[s2 * T + i]) {
            scratch[s2 * T + i] = v;
            scratch_arg[s2 * T + i] = static_cast<unsigned>(s * T + i);
          }
        }
      }
    }
  } else {
    // Every column s2 gets at least the best background term; a listed entry adds to its background,
    // so the best of the listed terms and the best background term is the maximum over all s.
    std::array<double, capacity::kMaxTasks> best{};
    std::array<unsigned, capacity::kMaxTasks> best_arg{};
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
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      std::copy(best.begin(), best.begin() + T, scratch + s2 * T);
      std::copy(best_arg.begin(), best_arg.begin() + T, scratch_arg + s2 * T);
    }
    for (std::size_t s = 0; s < S; ++s) {
      for (std::uint32_t k = m.successor_begin[s]; k < m.successor_begin[s + 1]; ++k) {
        const std::size_t s2 = m.successor[k];
        for (std::size_t i = 0; i < T; ++i) {
          const double v =
              joint[s * T + i] * (m.subtask_background[s * T + i] + m.successor_value[std::size_t{k} * T + i]);
          if (v > scratch[s2 * T + i]) {
            scratch[s2 * T + i] = v;
            scratch_arg[s2 * T + i] = static_cast<unsigned>(s * T + i);
          }
        }
      }
    }
  }
  // out(s2, j) = max_i mu(s2, i) P(j | i, s2)
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    const double* mu = scratch + s2 * T;
    const unsigned* mu_arg = scratch_arg + s2 * T;
    double* o = out + s2 * T;
    unsigned* a = arg + s2 * T;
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
      continue;
    }
    const double* u = &m.task_background[s2 * T];
    double c = -1.0;
    unsigned c_arg = 0;
    for (std::size_t i = 0; i < T; ++i) {
      if (mu[i] * u[i] > c) {
        c = mu[i] * u[i];
        c_arg = mu_arg[i];
      }
    }
    std::fill(o, o + T, c);
    std::fill(a, a + T, c_arg);
    for (std::uint32_t k = m.task_entry_begin[s2]; k < m.task_entry_begin[s2 + 1]; ++k) {
      const std::size_t i = m.task_entry_from[k], j = m.task_entry_to[k];
      const double v = mu[i] * (u[i] + m.task_entry_value[k]);
      if (v > o[j]) {
        o[j] = v;
        a[j] = mu_arg[i];
      }
    }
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

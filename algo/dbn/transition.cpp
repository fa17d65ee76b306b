#include "algo/dbn/transition.hpp"

#include <algorithm>
#include <array>

#include "algo/capacity.hpp"
#include "algo/simd.hpp"

namespace taskrec::dbn {

namespace {

using TaskRow = std::array<double, capacity::kMaxTasks>;

// Tasks per gathered block: 16 doubles are four AVX2 or two AVX-512 registers of sums, which stay in
// registers across all predecessors of a destination (measured on |T| = 64, |S| = 2048: blocks of 16 beat
// 8, 32 and 64, which spill).
constexpr std::size_t kBlock = 16;
constexpr std::size_t kSmallBlock = 4;

// Sums over tasks with eight independent partial sums (one AVX-512 or two AVX2 registers), so that the
// additions do not wait for each other.
constexpr std::size_t kLanes = 8;

inline double sum_of(const double* a, std::size_t n) {
  double lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] += a[i + l];
  for (; i < n; ++i) lane[0] += a[i];
  return ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

inline double dot(const double* a, const double* b, std::size_t n) {
  double lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] += a[i + l] * b[i + l];
  for (; i < n; ++i) lane[0] += a[i] * b[i];
  return ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

// The joint a step propagates: either a table, joint(s, i) = table[s * |T| + i], or (Weighted) a table
// times a weight per subtask, joint(s, i) = table[s * stride + i] * weight[s], never formed: with stride
// |T| the filter's evidence update (prediction times weight, see propagate_weighted()), with stride 0 the
// product of marginals of Boyen-Koller (see propagate_product()).
template <bool Weighted>
struct Joint {
  const double* table;
  const double* weight;  // Weighted only
  std::size_t stride;    // between the rows of `table`: |T|, or 0 for one row shared by every subtask
  const double* row(std::size_t s) const { return table + s * stride; }
  double scale(std::size_t s) const {
    if constexpr (Weighted) return weight[s];
    return 1.0;
  }
};

// row[i0 .. i0+B) = background + sum over the listed predecessors k of joint(from[k], .) * value(k, .).
template <std::size_t B, bool Weighted>
inline void gather_block(Joint<Weighted> joint, std::size_t T, const std::uint32_t* from, const float* values,
                         std::uint32_t begin, std::uint32_t end, std::size_t i0, const double* background,
                         double* row) {
  double sum[B];
  for (std::size_t i = 0; i < B; ++i) sum[i] = background[i0 + i];
  for (std::uint32_t k = begin; k < end; ++k) {
    const double* __restrict b = joint.row(from[k]) + i0;
    const float* __restrict v = values + std::size_t{k} * T + i0;
    if constexpr (Weighted) {
      const double w = joint.scale(from[k]);
      for (std::size_t i = 0; i < B; ++i) sum[i] += (b[i] * w) * static_cast<double>(v[i]);
    } else {
      for (std::size_t i = 0; i < B; ++i) sum[i] += b[i] * static_cast<double>(v[i]);
    }
  }
  for (std::size_t i = 0; i < B; ++i) row[i0 + i] = sum[i];
}

// row(i) = sum_s joint(s, i) P(s2 | s, i); `background(i)` = sum_s joint(s, i) q(s, i) for sparse storage.
template <bool Weighted>
inline void gather_row(const TaskModel& m, Joint<Weighted> joint, const double* background, std::size_t s2,
                       double* row) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  if (m.storage == Storage::kDense) {
    std::fill(row, row + T, 0.0);
    const double* table = &m.subtask_dense[s2 * S * T];
    for (std::size_t s = 0; s < S; ++s) {
      const double* b = joint.row(s);
      const double* p = table + s * T;
      const double w = joint.scale(s);
      for (std::size_t i = 0; i < T; ++i) row[i] += (b[i] * w) * p[i];
    }
    return;
  }
  // Blocks of tasks whose sums stay in registers across all predecessors of s2 (a plain loop over the row
  // would store and reload it once per predecessor, since `row` might alias `joint`).
  const std::uint32_t begin = m.listed_begin[s2], end = m.listed_begin[s2 + 1];
  const std::uint32_t* from = m.listed_from.data();
  const float* values = m.listed_value.data();
  std::size_t i0 = 0;
  for (; i0 + kBlock <= T; i0 += kBlock) gather_block<kBlock, Weighted>(joint, T, from, values, begin, end, i0, background, row);
  for (; i0 + kSmallBlock <= T; i0 += kSmallBlock)
    gather_block<kSmallBlock, Weighted>(joint, T, from, values, begin, end, i0, background, row);
  for (; i0 < T; ++i0) gather_block<1, Weighted>(joint, T, from, values, begin, end, i0, background, row);
}

// o(j) = sum_i row(i) P(j | i, s2)
inline void task_row(const TaskModel& m, std::size_t s2, const double* row, double* o) {
  const std::size_t T = m.tasks();
  if (m.storage == Storage::kDense) {
    std::fill(o, o + T, 0.0);
    const double* table = &m.task_dense[s2 * T * T];
    for (std::size_t i = 0; i < T; ++i) {
      const double* p = table + i * T;
      for (std::size_t j = 0; j < T; ++j) o[j] += row[i] * p[j];
    }
    return;
  }
  const double* u = &m.task_background[s2 * T];
  const double* stay = &m.task_stay[s2 * T];
  const double c = dot(row, u, T);
  for (std::size_t j = 0; j < T; ++j) o[j] = c + row[j] * stay[j];
  for (std::uint32_t k = m.task_entry_begin[s2]; k < m.task_entry_begin[s2 + 1]; ++k) {
    o[m.task_entry_to[k]] += row[m.task_entry_from[k]] * m.task_entry_value[k];
  }
}

// Always inlined into the (cloned) public functions, so that it is compiled for each clone's target.
template <bool Weighted>
[[gnu::always_inline]] inline void propagate_joint(const TaskModel& m, Joint<Weighted> joint, double* out,
                                                   double* tasks, double* subtasks,
                                                   const double* known_background) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  TaskRow own{};
  const double* background = known_background;
  if (m.storage == Storage::kSparse && !background) {
    for (std::size_t s = 0; s < S; ++s) {
      const double* b = joint.row(s);
      const double* q = &m.subtask_background[s * T];
      const double w = joint.scale(s);
      for (std::size_t i = 0; i < T; ++i) own[i] += (b[i] * w) * q[i];
    }
  }
  if (!background) background = own.data();
  if (tasks) std::fill(tasks, tasks + T, 0.0);
  TaskRow row;
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    gather_row(m, joint, background, s2, row.data());
    double* o = out + s2 * T;
    task_row(m, s2, row.data(), o);
    if (tasks) {
      for (std::size_t j = 0; j < T; ++j) tasks[j] += o[j];
      subtasks[s2] = sum_of(o, T);
    }
  }
}

}  // namespace

TASKREC_SIMD_CLONES
void weigh(const TaskModel& m, const double* prior, const double* weight, double* joint, double* tasks,
           double* background) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::fill(tasks, tasks + T, 0.0);
  const bool sparse = m.storage == Storage::kSparse && background;
  if (sparse) std::fill(background, background + T, 0.0);
  TaskRow row;
  for (std::size_t s = 0; s < S; ++s) {
    const double w = weight[s];
    const double* __restrict p = prior + s * T;
    double* __restrict j = joint ? joint + s * T : row.data();
    for (std::size_t i = 0; i < T; ++i) {
      j[i] = p[i] * w;
      tasks[i] += j[i];
    }
    if (sparse) {
      const double* __restrict q = &m.subtask_background[s * T];
      for (std::size_t i = 0; i < T; ++i) background[i] += j[i] * q[i];
    }
  }
}

TASKREC_SIMD_CLONES
void propagate(const TaskModel& m, const double* joint, double* out, double* tasks, double* subtasks,
               const double* background) {
  propagate_joint(m, Joint<false>{joint, nullptr, m.tasks()}, out, tasks, subtasks, background);
}

TASKREC_SIMD_CLONES
void propagate_weighted(const TaskModel& m, const double* prior, const double* weight, double* out, double* tasks,
                        double* subtasks, const double* background) {
  propagate_joint(m, Joint<true>{prior, weight, m.tasks()}, out, tasks, subtasks, background);
}

TASKREC_SIMD_CLONES
void propagate_product(const TaskModel& m, const double* subtask, const double* task, double* out, double* tasks,
                       double* subtasks) {
  propagate_joint(m, Joint<true>{task, subtask, 0}, out, tasks, subtasks, nullptr);
}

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
  TaskRow mu;
  std::array<unsigned, capacity::kMaxTasks> mu_arg{};
  for (std::size_t s2 = 0; s2 < S; ++s2) {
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
      std::copy(best.begin(), best.begin() + T, mu.begin());
      std::copy(best_arg.begin(), best_arg.begin() + T, mu_arg.begin());
      for (std::uint32_t k = m.listed_begin[s2]; k < m.listed_begin[s2 + 1]; ++k) {
        const std::size_t s = m.listed_from[k];
        for (std::size_t i = 0; i < T; ++i) {
          const double v = joint[s * T + i] * (m.subtask_background[s * T + i] + m.listed_value[std::size_t{k} * T + i]);
          if (v > mu[i]) {
            mu[i] = v;
            mu_arg[i] = static_cast<unsigned>(s * T + i);
          }
        }
      }
    }
    // out(s2, j) = max_i mu(i) P(j | i, s2)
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

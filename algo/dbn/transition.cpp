#include "algo/dbn/transition.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <type_traits>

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
constexpr std::size_t kSingleBlock = 32;

// Sums over tasks with eight independent partial sums (one AVX-512 or two AVX2 registers), so that the
// additions do not wait for each other.
constexpr std::size_t kLanes = 8;

template <class V>
inline double sum_of(const V* a, std::size_t n) {
  double lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] += a[i + l];
  for (; i < n; ++i) lane[0] += a[i];
  return ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

template <class V>
inline V dot(const V* a, const V* b, std::size_t n) {
  V lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] += a[i + l] * b[i + l];
  for (; i < n; ++i) lane[0] += a[i] * b[i];
  return ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

// The joint a step propagates: either a table, joint(s, i) = table[s * |T| + i], or (Weighted) a table
// times a weight per subtask, joint(s, i) = table[s * stride + i] * weight[s], never formed: with stride
// |T| the filter's evidence update (prediction times weight, see propagate_weighted()), with stride 0 the
// product of marginals of Boyen-Koller (see propagate_product()). V: double, or float for the
// single-precision step.
template <bool Weighted, class V = double>
struct Joint {
  const V* table;
  const V* weight;    // Weighted only
  std::size_t stride; // between the rows of `table`: |T|, or 0 for one row shared by every subtask
  const V* row(std::size_t s) const { return table + s * stride; }
  V scale(std::size_t s) const {
    if constexpr (Weighted) return weight[s];
    return V{1};
  }
};

// The sparse tables of one precision: the model's own (double) or its SingleTables (float).
template <class V>
struct Tables;
template <>
struct Tables<double> {
  const double *subtask_background, *subtask_backoff, *task_background, *task_stay, *task_entry_value;
  const std::uint16_t *task_entry_from, *task_entry_to;
  explicit Tables(const TaskModel& m)
      : subtask_background(m.subtask_background.data()),
        subtask_backoff(m.subtask_backoff.empty() ? nullptr : m.subtask_backoff.data()),
        task_background(m.task_background.data()),
        task_stay(m.task_stay.data()), task_entry_value(m.task_entry_value.data()),
        task_entry_from(m.task_entry_from.data()), task_entry_to(m.task_entry_to.data()) {}
};
template <>
struct Tables<float> {
  const float *subtask_background, *subtask_backoff, *task_background, *task_stay, *task_entry_value;
  const std::uint8_t *task_entry_from, *task_entry_to;
  explicit Tables(const TaskModel& m)
      : subtask_background(m.single.subtask_background.data()),
        subtask_backoff(m.single.subtask_backoff.empty() ? nullptr : m.single.subtask_backoff.data()),
        task_background(m.single.task_background.data()),
        task_stay(m.single.task_stay.data()), task_entry_value(m.single.task_entry_value.data()),
        task_entry_from(m.single.task_entry_from.data()), task_entry_to(m.single.task_entry_to.data()) {}
};

// row[i0 .. i0+B) = background + sum over the listed predecessors k of joint(from[k], .) * value(k, .).
template <std::size_t B, bool Weighted, class V>
[[gnu::always_inline]] inline void gather_block(Joint<Weighted, V> joint, std::size_t T, const std::uint32_t* from, const float* values,
                         std::uint32_t begin, std::uint32_t end, std::size_t i0, const V* background,
                         const V* shape, V* row) {
  V sum[B];
  if (shape) {
    for (std::size_t i = 0; i < B; ++i) sum[i] = background[i0 + i] * shape[i0 + i];
  } else {
    for (std::size_t i = 0; i < B; ++i) sum[i] = background[i0 + i];
  }
  for (std::uint32_t k = begin; k < end; ++k) {
    const V* __restrict b = joint.row(from[k]) + i0;
    const float* __restrict v = values + std::size_t{k} * T + i0;
    if constexpr (Weighted) {
      const V w = joint.scale(from[k]);
      for (std::size_t i = 0; i < B; ++i) sum[i] += (b[i] * w) * static_cast<V>(v[i]);
    } else {
      for (std::size_t i = 0; i < B; ++i) sum[i] += b[i] * static_cast<V>(v[i]);
    }
  }
  for (std::size_t i = 0; i < B; ++i) row[i0 + i] = sum[i];
}

// gather_block in single precision with GCC vector types of 16 floats (one AVX-512 register, two AVX2,
// four SSE): written out because GCC unrolls the plain loop over predecessors by two and then leaves its
// float body scalar (measured on |T| = 64, |S| = 2048: the step took longer in float than in double).
using Floats = float __attribute__((vector_size(64), aligned(4)));  // aligned(4): unaligned loads
constexpr std::size_t kFloats = 16;

template <std::size_t N, bool Weighted>
[[gnu::always_inline]] inline void gather_block_single(Joint<Weighted, float> joint, std::size_t T, const std::uint32_t* from,
                                const float* values, std::uint32_t begin, std::uint32_t end, std::size_t i0,
                                const float* background, const float* shape, float* row) {
  Floats sum[N];
  for (std::size_t n = 0; n < N; ++n) sum[n] = *reinterpret_cast<const Floats*>(background + i0 + n * kFloats);
  if (shape) {
    for (std::size_t n = 0; n < N; ++n) sum[n] *= *reinterpret_cast<const Floats*>(shape + i0 + n * kFloats);
  }
  for (std::uint32_t k = begin; k < end; ++k) {
    const float* b = joint.row(from[k]) + i0;
    const float* v = values + std::size_t{k} * T + i0;
    const float w = joint.scale(from[k]);
    for (std::size_t n = 0; n < N; ++n) {
      const Floats bn = *reinterpret_cast<const Floats*>(b + n * kFloats);
      const Floats vn = *reinterpret_cast<const Floats*>(v + n * kFloats);
      if constexpr (Weighted) {
        sum[n] += (bn * w) * vn;
      } else {
        sum[n] += bn * vn;
      }
    }
  }
  for (std::size_t n = 0; n < N; ++n) *reinterpret_cast<Floats*>(row + i0 + n * kFloats) = sum[n];
}

// sum_i a[i] b[i] in float, 16 lanes (the plain loop with 8 float lanes was compiled into a horizontal
// reduction per step of the loop: the task pass took 245 us instead of about 150 on |T| = 64, |S| = 2048).
inline float dot_single(const float* a, const float* b, std::size_t n) {
  Floats lanes = {};
  std::size_t i = 0;
  for (; i + kFloats <= n; i += kFloats) {
    lanes += *reinterpret_cast<const Floats*>(a + i) * *reinterpret_cast<const Floats*>(b + i);
  }
  float sum = 0.0f;
  for (std::size_t l = 0; l < kFloats; ++l) sum += lanes[l];
  for (; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

// tasks[j] += o[j] for every j and the sum of o, both in double, 8 values a time (converted as vectors:
// the plain loop's conversions stayed scalar).
using Doubles = double __attribute__((vector_size(64), aligned(8)));
using Floats8 = float __attribute__((vector_size(32), aligned(4)));
inline double add_to_marginal(const float* o, std::size_t T, double* tasks) {
  Doubles lanes = {};
  std::size_t j = 0;
  for (; j + 8 <= T; j += 8) {
    const Doubles d = __builtin_convertvector(*reinterpret_cast<const Floats8*>(o + j), Doubles);
    *reinterpret_cast<Doubles*>(tasks + j) += d;
    lanes += d;
  }
  double sum = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
  for (; j < T; ++j) {
    tasks[j] += static_cast<double>(o[j]);
    sum += static_cast<double>(o[j]);
  }
  return sum;
}

// row(i) = sum_s joint(s, i) P(s2 | s, i); `background(i)` = sum_s joint(s, i) q(s, i) for sparse storage,
// times the back-off shape of s2 (`shape_all`, [s2 * |T| + i]) when the model has one.
template <bool Weighted, class V>
[[gnu::always_inline]] inline void gather_row(const TaskModel& m, Joint<Weighted, V> joint, const V* background, const V* shape_all,
                       std::size_t s2, V* row) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  if constexpr (std::is_same_v<V, double>) {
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
  }
  // Blocks of tasks whose sums stay in registers across all predecessors of s2 (a plain loop over the row
  // would store and reload it once per predecessor, since `row` might alias `joint`).
  const std::uint32_t begin = m.listed_begin[s2], end = m.listed_begin[s2 + 1];
  const std::uint32_t* from = m.listed_from.data();
  const float* values = m.listed_value.data();
  const V* shape = shape_all ? shape_all + s2 * T : nullptr;
  std::size_t i0 = 0;
  if constexpr (std::is_same_v<V, float>) {
    constexpr std::size_t kN = kSingleBlock / kFloats;
    for (; i0 + kSingleBlock <= T; i0 += kSingleBlock)
      gather_block_single<kN, Weighted>(joint, T, from, values, begin, end, i0, background, shape, row);
    for (; i0 + kFloats <= T; i0 += kFloats)
      gather_block_single<1, Weighted>(joint, T, from, values, begin, end, i0, background, shape, row);
  } else {
    for (; i0 + kBlock <= T; i0 += kBlock)
      gather_block<kBlock, Weighted, V>(joint, T, from, values, begin, end, i0, background, shape, row);
  }
  for (; i0 + kSmallBlock <= T; i0 += kSmallBlock)
    gather_block<kSmallBlock, Weighted, V>(joint, T, from, values, begin, end, i0, background, shape, row);
  for (; i0 < T; ++i0) gather_block<1, Weighted, V>(joint, T, from, values, begin, end, i0, background, shape, row);
}

// o(j) = sum_i row(i) P(j | i, s2)
template <class V>
[[gnu::always_inline]] inline void task_row(const TaskModel& m, const Tables<V>& t, std::size_t s2, const V* row, V* o) {
  const std::size_t T = m.tasks();
  if constexpr (std::is_same_v<V, double>) {
    if (m.storage == Storage::kDense) {
      std::fill(o, o + T, 0.0);
      const double* table = &m.task_dense[s2 * T * T];
      for (std::size_t i = 0; i < T; ++i) {
        const double* p = table + i * T;
        for (std::size_t j = 0; j < T; ++j) o[j] += row[i] * p[j];
      }
      return;
    }
  }
  const V* u = t.task_background + s2 * T;
  const V* stay = t.task_stay + s2 * T;
  V c;
  if constexpr (std::is_same_v<V, float>) {
    c = dot_single(row, u, T);
  } else {
    c = dot(row, u, T);
  }
  for (std::size_t j = 0; j < T; ++j) o[j] = c + row[j] * stay[j];
  for (std::uint32_t k = m.task_entry_begin[s2]; k < m.task_entry_begin[s2 + 1]; ++k) {
    o[t.task_entry_to[k]] += row[t.task_entry_from[k]] * t.task_entry_value[k];
  }
}

// The restart's weight per destination task: r(j) = restart · sum_{i != j} m(i) P(j | i) for the task
// marginal m of the propagated joint, P(j | i) = prior(j) / (1 - prior(i)). O(|T|).
[[gnu::always_inline]] inline void restart_weights(const TaskModel& m, const double* marginal, double* r) {
  const std::size_t T = m.tasks();
  double total = 0.0;
  for (std::size_t i = 0; i < T; ++i) total += m.task_prior[i] < 1.0 ? marginal[i] / (1.0 - m.task_prior[i]) : 0.0;
  for (std::size_t j = 0; j < T; ++j) {
    const double own = m.task_prior[j] < 1.0 ? marginal[j] / (1.0 - m.task_prior[j]) : 0.0;
    r[j] = m.restart * m.task_prior[j] * (total - own);
  }
}

// The task marginal of a joint, for the restart.
template <bool Weighted, class V>
[[gnu::always_inline]] inline void joint_marginal(const TaskModel& m, Joint<Weighted, V> joint, double* marginal) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::fill(marginal, marginal + T, 0.0);
  for (std::size_t s = 0; s < S; ++s) {
    const V* b = joint.row(s);
    const V w = joint.scale(s);
    for (std::size_t i = 0; i < T; ++i) marginal[i] += static_cast<double>(b[i] * w);
  }
}

// Whether the model restarts (a restart needs another task to go to).
inline bool restarts(const TaskModel& m) { return m.restart > 0.0 && m.tasks() > 1; }

// Always inlined into the (cloned) public functions, so that it is compiled for each clone's target.
template <bool Weighted>
[[gnu::always_inline]] inline void propagate_joint(const TaskModel& m, Joint<Weighted> joint, double* out,
                                                   double* tasks, double* subtasks,
                                                   const double* known_background) {
  using V = double;
  const std::size_t T = m.tasks(), S = m.subtasks();
  const Tables<V> tables(m);
  alignas(kCacheLine) TaskRow own{};
  const double* background = known_background;
  if (m.storage == Storage::kSparse && !background) {
    for (std::size_t s = 0; s < S; ++s) {
      const V* b = joint.row(s);
      const V* q = tables.subtask_background + s * T;
      const V w = joint.scale(s);
      for (std::size_t i = 0; i < T; ++i) own[i] += (b[i] * w) * q[i];
    }
  }
  if (!background) background = own.data();
  if (tasks) std::fill(tasks, tasks + T, 0.0);
  const bool restart = restarts(m);
  alignas(kCacheLine) TaskRow restart_weight;
  if (restart) {
    TaskRow marginal;
    joint_marginal(m, joint, marginal.data());
    restart_weights(m, marginal.data(), restart_weight.data());
  }
  const double keep = 1.0 - m.restart;
  alignas(kCacheLine) std::array<V, capacity::kMaxTasks> row;
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    gather_row(m, joint, background, tables.subtask_backoff, s2, row.data());
    double* o = out + s2 * T;
    task_row(m, tables, s2, row.data(), o);
    if (restart) {
      const double* init = &m.subtask_init[s2 * T];
      for (std::size_t j = 0; j < T; ++j) o[j] = keep * o[j] + restart_weight[j] * init[j];
    }
    if (tasks) {
      for (std::size_t j = 0; j < T; ++j) tasks[j] += o[j];
      subtasks[s2] = sum_of(o, T);
    }
  }
}

// The background term of the sparse table for a float joint, in double.
template <bool Weighted>
[[gnu::always_inline]] inline void background_single(const TaskModel& m, Joint<Weighted, float> joint, double* own) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::fill(own, own + T, 0.0);
  const float* q_all = m.single.subtask_background.data();
  for (std::size_t s = 0; s < S; ++s) {
    const float* b = joint.row(s);
    const float* q = q_all + s * T;
    const float w = joint.scale(s);
    for (std::size_t i = 0; i < T; ++i) own[i] += static_cast<double>((b[i] * w) * q[i]);
  }
}

}  // namespace

// Single precision runs in two passes, each a function of its own: every gathered row into `out` first,
// then the task transition of each row in place (from a copy in L1) with the marginals. The gather is
// then one stream of listed masses with vector sums, not interrupted by the scalar loop over the task
// switches (|T| = 64, |S| = 2048: about 15 us per step less than one pass, measured alternately; the rows,
// 0.5 MiB, stay in L2 between the passes), and each pass can be timed alone. `background`: |T| floats,
// the gather's start. Not in the header: the step's internals.
namespace single_precision {

TASKREC_SIMD_CLONES
void gather_pass(const TaskModel& m, const float* table, const float* weight, std::size_t stride,
                 const float* background, float* out) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  const float* shape = m.single.subtask_backoff.empty() ? nullptr : m.single.subtask_backoff.data();
  if (weight) {
    const Joint<true, float> joint{table, weight, stride};
    for (std::size_t s2 = 0; s2 < S; ++s2) gather_row(m, joint, background, shape, s2, out + s2 * T);
  } else {
    const Joint<false, float> joint{table, nullptr, stride};
    for (std::size_t s2 = 0; s2 < S; ++s2) gather_row(m, joint, background, shape, s2, out + s2 * T);
  }
}

TASKREC_SIMD_CLONES
void task_pass(const TaskModel& m, float* out, double* tasks, double* subtasks, const double* restart_weight) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  const Tables<float> tables(m);
  if (tasks) std::fill(tasks, tasks + T, 0.0);
  const float keep = static_cast<float>(1.0 - m.restart);
  alignas(kCacheLine) std::array<float, capacity::kMaxTasks> row;
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    float* o = out + s2 * T;
    std::copy(o, o + T, row.data());
    task_row(m, tables, s2, row.data(), o);
    if (restart_weight) {
      const double* init = &m.subtask_init[s2 * T];
      for (std::size_t j = 0; j < T; ++j) o[j] = keep * o[j] + static_cast<float>(restart_weight[j] * init[j]);
    }
    if (tasks) subtasks[s2] = add_to_marginal(o, T, tasks);
  }
}

}  // namespace single_precision

namespace {

// The single-precision step: the background term (given, or summed here), then the two passes.
template <bool Weighted>
[[gnu::always_inline]] inline void propagate_single(const TaskModel& m, Joint<Weighted, float> joint, float* out,
                                                    double* tasks, double* subtasks,
                                                    const double* known_background) {
  const std::size_t T = m.tasks();
  alignas(kCacheLine) TaskRow own;
  const double* background = known_background;
  if (!background) {
    background_single(m, joint, own.data());
    background = own.data();
  }
  alignas(kCacheLine) std::array<float, capacity::kMaxTasks> start;
  for (std::size_t i = 0; i < T; ++i) start[i] = static_cast<float>(background[i]);
  alignas(kCacheLine) TaskRow restart_weight;
  const bool restart = restarts(m);
  if (restart) {
    TaskRow marginal;
    joint_marginal(m, joint, marginal.data());
    restart_weights(m, marginal.data(), restart_weight.data());
  }
  single_precision::gather_pass(m, joint.table, Weighted ? joint.weight : nullptr, joint.stride, start.data(), out);
  single_precision::task_pass(m, out, tasks, subtasks, restart ? restart_weight.data() : nullptr);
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

TASKREC_SIMD_CLONES
void weigh(const TaskModel& m, const float* prior, const float* weight, double* tasks, double* background) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::fill(tasks, tasks + T, 0.0);
  const bool sparse = background != nullptr;
  if (sparse) std::fill(background, background + T, 0.0);
  const float* q_all = m.single.subtask_background.data();
  for (std::size_t s = 0; s < S; ++s) {
    const float w = weight[s];
    const float* __restrict p = prior + s * T;
    if (!sparse) {
      for (std::size_t i = 0; i < T; ++i) tasks[i] += static_cast<double>(p[i] * w);
      continue;
    }
    const float* __restrict q = q_all + s * T;
    for (std::size_t i = 0; i < T; ++i) {
      const float j = p[i] * w;
      tasks[i] += static_cast<double>(j);
      background[i] += static_cast<double>(j * q[i]);
    }
  }
}

TASKREC_SIMD_CLONES
void propagate(const TaskModel& m, const float* joint, float* out, double* tasks, double* subtasks,
               const double* background) {
  propagate_single(m, Joint<false, float>{joint, nullptr, m.tasks()}, out, tasks, subtasks, background);
}

TASKREC_SIMD_CLONES
void propagate_weighted(const TaskModel& m, const float* prior, const float* weight, float* out, double* tasks,
                        double* subtasks, const double* background) {
  propagate_single(m, Joint<true, float>{prior, weight, m.tasks()}, out, tasks, subtasks, background);
}

TASKREC_SIMD_CLONES
void propagate_product(const TaskModel& m, const float* subtask, const float* task, float* out, double* tasks,
                       double* subtasks) {
  propagate_single(m, Joint<true, float>{task, subtask, 0}, out, tasks, subtasks, nullptr);
}

}  // namespace taskrec::dbn

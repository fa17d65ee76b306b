#include "algo/dbn/joint_table.hpp"

#include "algo/capacity.hpp"
#include "algo/simd.hpp"

namespace taskrec::dbn {

namespace {

// Eight doubles: one AVX-512 register, two AVX2 ones. Rows of the table are 64-byte aligned.
using Doubles = double __attribute__((vector_size(64), aligned(64)));
using DoublesU = double __attribute__((vector_size(64), aligned(8)));  // for `out`, 8-byte aligned
constexpr std::size_t kDoubles = 8;

// out[n0 .. n0 + 8B) = sum_k x[k] A[k][n0 .. n0 + 8B): B independent sums that stay in registers over
// all rows (eight of them keep two multiply-add units busy despite the adds' latency).
template <std::size_t B>
[[gnu::always_inline]] inline void columns(const double* a, std::size_t stride, const double* x, std::size_t rows,
                                           std::size_t n0, double* out) {
  Doubles sum[B] = {};
  const double* p = a + n0;
  for (std::size_t k = 0; k < rows; ++k, p += stride) {
    const double v = x[k];
    for (std::size_t b = 0; b < B; ++b) sum[b] += v * *reinterpret_cast<const Doubles*>(p + b * kDoubles);
  }
  for (std::size_t b = 0; b < B; ++b) *reinterpret_cast<DoublesU*>(out + n0 + b * kDoubles) = sum[b];
}

// The loops over the |T| tasks of a row, with |T| a constant for the small counts the table serves (kT > 0:
// unrolled, the sums in registers) or read at run time (kT = 0). Always inlined into the (cloned) public
// functions, so that they are compiled for each clone's target.
template <std::size_t kT>
[[gnu::always_inline]] inline void weigh_rows(std::size_t T, std::size_t S, const double* prior, const double* weight,
                                              const double* subtask, double* x, double* tasks) {
  const std::size_t n = kT ? kT : T;
  double sum[capacity::kMaxTasks];
  for (std::size_t i = 0; i < n; ++i) sum[i] = 0.0;
  for (std::size_t s = 0; s < S; ++s) {
    const double w = weight[s];
    const double* __restrict p = prior + s * n;
    double* __restrict o = x + s * n;
    for (std::size_t i = 0; i < n; ++i) {
      o[i] = p[i] * w;
      sum[i] += o[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i) tasks[i] = sum[i];
  if (!subtask) return;
  for (std::size_t s = 0; s < S; ++s) {
    const double u = subtask[s];
    double* __restrict o = x + s * n;
    for (std::size_t i = 0; i < n; ++i) o[i] = u * sum[i];
  }
}

template <std::size_t kT>
[[gnu::always_inline]] inline void marginal_rows(std::size_t T, std::size_t S, const double* out, double* tasks,
                                                 double* subtasks) {
  const std::size_t n = kT ? kT : T;
  double task_sum[capacity::kMaxTasks];
  for (std::size_t j = 0; j < n; ++j) task_sum[j] = 0.0;
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    const double* o = out + s2 * n;
    double sum = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      task_sum[j] += o[j];
      sum += o[j];
    }
    subtasks[s2] = sum;
  }
  for (std::size_t j = 0; j < n; ++j) tasks[j] = task_sum[j];
}

}  // namespace

bool uses_joint_table(const TaskModel& m) {
  return m.precision == Precision::kDouble && m.tasks() * m.subtasks() <= capacity::kJointTableStates;
}

void build_joint_table(const TaskModel& m, JointTable& table) {
  table = JointTable{};
  if (!uses_joint_table(m)) return;
  const std::size_t T = m.tasks(), S = m.subtasks(), N = T * S;
  table.states = N;
  table.stride = (N + kDoubles - 1) / kDoubles * kDoubles;
  table.a.assign(N * table.stride, 0.0);
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t i = 0; i < T; ++i) {
      double* row = &table.a[(s * T + i) * table.stride];
      for (std::size_t s2 = 0; s2 < S; ++s2)
        for (std::size_t j = 0; j < T; ++j) row[s2 * T + j] = m.joint_transition(i, s, j, s2);
    }
}

TASKREC_SIMD_CLONES
void weigh_table(std::size_t T, std::size_t S, const double* prior, const double* weight, const double* subtask,
                 double* x, double* tasks) {
  switch (T) {
    case 1: return weigh_rows<1>(T, S, prior, weight, subtask, x, tasks);
    case 2: return weigh_rows<2>(T, S, prior, weight, subtask, x, tasks);
    case 3: return weigh_rows<3>(T, S, prior, weight, subtask, x, tasks);
    case 4: return weigh_rows<4>(T, S, prior, weight, subtask, x, tasks);
    case 8: return weigh_rows<8>(T, S, prior, weight, subtask, x, tasks);
    default: return weigh_rows<0>(T, S, prior, weight, subtask, x, tasks);
  }
}

TASKREC_SIMD_CLONES
void propagate_table(const JointTable& table, std::size_t T, const double* x, double* out, double* tasks,
                     double* subtasks) {
  const double* a = table.a.data();
  const std::size_t stride = table.stride, rows = table.states;
  std::size_t n0 = 0;
  for (; n0 + 8 * kDoubles <= stride; n0 += 8 * kDoubles) columns<8>(a, stride, x, rows, n0, out);
  if (n0 + 4 * kDoubles <= stride) {
    columns<4>(a, stride, x, rows, n0, out);
    n0 += 4 * kDoubles;
  }
  if (n0 + 2 * kDoubles <= stride) {
    columns<2>(a, stride, x, rows, n0, out);
    n0 += 2 * kDoubles;
  }
  if (n0 < stride) columns<1>(a, stride, x, rows, n0, out);
  const std::size_t S = rows / T;
  switch (T) {
    case 1: return marginal_rows<1>(T, S, out, tasks, subtasks);
    case 2: return marginal_rows<2>(T, S, out, tasks, subtasks);
    case 3: return marginal_rows<3>(T, S, out, tasks, subtasks);
    case 4: return marginal_rows<4>(T, S, out, tasks, subtasks);
    case 8: return marginal_rows<8>(T, S, out, tasks, subtasks);
    default: return marginal_rows<0>(T, S, out, tasks, subtasks);
  }
}

}  // namespace taskrec::dbn

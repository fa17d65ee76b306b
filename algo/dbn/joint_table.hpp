#pragma once
// The filter step of a small model: its whole slice-to-slice dynamics as one matrix.
//
//   A[k][n] = P(S_{t+1} = s2, T_{t+1} = j | S_t = s, T_t = i),   k = s·|T| + i,  n = s2·|T| + j,
//
// the subtask and task transitions, the back-off shape and the restart together (TaskModel::
// joint_transition()), whatever the model's storage. The prediction of the next slice is then one
// vector-matrix product over contiguous rows, out = x A, with no index lists and no blocks of |T| tasks.
// The factored step (transition.hpp) does O(|T|·(|S| + nnz)) work, far less, but through short loops
// over |T| values and the listed predecessors of each destination; with |T| = 3 and |S| = 21 (the paper's
// model) their fixed cost per destination is most of the step (docs/benchmarks.md). The product costs
// (|T|·|S|)² multiply-adds, so it is used only up to capacity::kJointTableStates states.
//
// Exact up to rounding: each entry is one product of the model's probabilities, and the sums run in a
// different order than the factored step's, so results agree with it to about 1e-16 relative.
#include <cstddef>

#include "algo/aligned.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

struct JointTable {
  std::size_t states = 0;   // |T|·|S|; 0: no table (the model is too large, or in single precision)
  std::size_t stride = 0;   // columns per row: states rounded up to 8 doubles (64 bytes), the padding 0
  AlignedVector<double> a;  // [k * stride + n]
};

// Whether the filter steps this model with a joint table: double precision and at most
// capacity::kJointTableStates states.
bool uses_joint_table(const TaskModel& model);

// Fills `table` from a valid model (allocates; at start-up). Leaves it empty (states 0) when
// uses_joint_table() is false.
void build_joint_table(const TaskModel& model, JointTable& table);

// The product's input, the belief x(s, i) over |T| = `tasks_count` tasks and |S| = `subtasks_count`
// subtasks: exact, x(s, i) = prior(s, i) * weight[s]; Boyen-Koller (`subtask` non-null), the product
// subtask[s] * tasks[i] of its marginals. tasks[i] = sum_s prior(s, i) * weight[s] either way, summed in
// the order weigh() sums it. Does not allocate.
void weigh_table(std::size_t tasks_count, std::size_t subtasks_count, const double* prior, const double* weight,
                 const double* subtask, double* x, double* tasks);

// out[n] = sum_k x[k] A[k][n] for the table's `stride` columns (the padding ones 0; `out` holds `stride`
// values), and the marginals of `out`: tasks[j] = sum_s2 out(s2, j), subtasks[s2] = sum_j out(s2, j),
// for |T| = `tasks_count`. Does not allocate.
void propagate_table(const JointTable& table, std::size_t tasks_count, const double* x, double* out, double* tasks,
                     double* subtasks);

}  // namespace taskrec::dbn

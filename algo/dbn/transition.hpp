#pragma once
// One slice of the DBN's dynamics without evidence: the joint over (T, S) at t+1 from the joint at t.
//   out(s2, j) = sum_{i, s} joint(s, i) P(s2 | s, i) P(j | i, s2)
// Joints are laid out subtask-major, task-minor: joint[s * |T| + i].
// Computed one destination row s2 at a time: gather m(s2, .) = sum_s joint(s, .) P(s2 | s, .) from the
// listed predecessors of s2 plus the background, then apply the task transition to that row, which is
// still in L1. Cost O(|T|·(|S| + nnz) + task entries) sparse, O(|T|·|S|² + |T|²·|S|) dense.
#include <cstddef>

#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

// `out` must not alias `joint`. With `tasks` and `subtasks` it also writes the (unnormalised) marginals
// of `out` in the same pass. `background`, for sparse storage: the background term
// b(i) = sum_s joint(s, i) q(s, i) when the caller has it already (from weigh()); computed here, in a
// pass over the joint of its own, when null. Does not allocate.
void propagate(const TaskModel& model, const double* joint, double* out, double* tasks = nullptr,
               double* subtasks = nullptr, const double* background = nullptr);

// The evidence update's pass: joint(s, .) = prior(s, .) * weight[s] for every s (written to `joint`
// unless it is null), with the task marginal tasks[i] = sum_s joint(s, i) and, for sparse storage and a
// non-null `background`, the background term of propagate() for this joint (|T| values, for propagate's
// `background`), so that a filter step passes over the joint once instead of twice. Does not allocate.
void weigh(const TaskModel& model, const double* prior, const double* weight, double* joint, double* tasks,
           double* background);

// propagate() of the joint prior(s, .) * weight[s] without forming it (each predecessor row is scaled
// as it is gathered): the filter's exact step, which then neither writes the joint nor reads it back.
// `out` must not alias `prior`. Same results as weigh() then propagate() up to rounding.
void propagate_weighted(const TaskModel& model, const double* prior, const double* weight, double* out,
                        double* tasks = nullptr, double* subtasks = nullptr, const double* background = nullptr);

// propagate() of the product joint(s, i) = subtask[s] * task[i] (Boyen-Koller's belief) without forming
// it: the gather then reads one row of |T| values instead of a predecessor row per listed transition.
// Same results as forming the product and propagate() up to rounding. Does not allocate.
void propagate_product(const TaskModel& model, const double* subtask, const double* task, double* out,
                       double* tasks = nullptr, double* subtasks = nullptr);

// The single-precision step (model.precision == Precision::kSingle, sparse storage): the same functions
// with the joint, the prediction and the weights in float and the model's SingleTables; the marginals and
// the background term are summed in double. weigh() here writes no joint (the filter never needs it).
void weigh(const TaskModel& model, const float* prior, const float* weight, double* tasks, double* background);
void propagate(const TaskModel& model, const float* joint, float* out, double* tasks = nullptr,
               double* subtasks = nullptr, const double* background = nullptr);
void propagate_weighted(const TaskModel& model, const float* prior, const float* weight, float* out,
                        double* tasks = nullptr, double* subtasks = nullptr, const double* background = nullptr);
void propagate_product(const TaskModel& model, const float* subtask, const float* task, float* out,
                       double* tasks = nullptr, double* subtasks = nullptr);

// The max-product counterpart, for the most probable path: out(s2, j) = max_{i,s} joint(s,i) P(s2|s,i)
// P(j|i,s2), and arg[s2 * |T| + j] the joint index s * |T| + i that attains it. Does not allocate.
void propagate_max(const TaskModel& model, const double* joint, double* out, unsigned* arg);

// Marginals of a joint: tasks[i] = sum_s joint(s, i), subtasks[s] = sum_i joint(s, i).
void marginals(const TaskModel& model, const double* joint, double* tasks, double* subtasks);

}  // namespace taskrec::dbn

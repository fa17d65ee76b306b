#pragma once
// One slice of the DBN's dynamics without evidence: the joint over (T, S) at t+1 from the joint at t.
//   out(s2, j) = sum_{i, s} joint(s, i) P(s2 | s, i) P(j | i, s2)
// Joints are laid out subtask-major, task-minor: joint[s * |T| + i].
// Cost O(|T|·(|S| + nnz) + |T|·|S| + task entries) with sparse storage, O(|T|·|S|² + |T|²·|S|) dense.
#include <cstddef>

#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

// `scratch` holds |T|·|S| doubles; `out` must not alias `joint`. Does not allocate.
void propagate(const TaskModel& model, const double* joint, double* scratch, double* out);

// The max-product counterpart, for the most probable path: out(s2, j) = max_{i,s} joint(s,i) P(s2|s,i)
// P(j|i,s2), and `arg[s2 * |T| + j]` the joint index s * |T| + i that attains it. `scratch` holds
// |T|·|S| doubles and `scratch_arg` |T|·|S| indices.
void propagate_max(const TaskModel& model, const double* joint, double* scratch, unsigned* scratch_arg,
                   double* out, unsigned* arg);

// Marginals of a joint: tasks[i] = sum_s joint(s, i), subtasks[s] = sum_i joint(s, i).
void marginals(const TaskModel& model, const double* joint, double* tasks, double* subtasks);

}  // namespace taskrec::dbn

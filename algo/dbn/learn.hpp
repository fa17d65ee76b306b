#pragma once
// Learning the task DBN's tables by counting over training sequences, with add-alpha smoothing.
//
//   P(T_1 = i)                  = (n(i) + a) / (N + a|T|)                 n(i): sequences of task i
//   P(S_1 = s | T_1 = i)        = (n(i, s) + a) / (n(i) + a|S|)            first subtasks
//   P(S_t = s2 | S_{t-1} = s, T_{t-1} = i) = (n(i, s, s2) + a) / (n(i, s) + a|S|)      t >= 2
//   P(T_t = j | T_{t-1} = i, S_t = s2)     = (n(i, s2, j) + a) / (n(i, s2) + a|T|)     t >= 2
// A training sequence has one task throughout (the paper's assumption that the task does not change),
// so n(i, s2, j) counts only j = i; the model still carries the smoothed switching mass.
//
// TaskSwitching::kPooled ties the task transition's parameters instead: one switching probability for
// every (task, subtask), counted over all transitions,
//   sigma = (n_switch + a) / (n_transitions + 2a),  P(T_t = j | T_{t-1} = i, S_t) = (1 - sigma) [j = i]
//                                                                                  + sigma / (|T| - 1) [j != i]
// The per-subtask count gives P(T_t | T_{t-1} = i, S_t) = 1/|T| wherever task i never showed S_t, so a
// filter on long real sessions re-draws the task at every step training did not show (docs/real-data.md).
// The smoothing mass is the background of the sparse storage; the counts are its listed entries.
//
// Smoothing::kWittenBell and kDeletedInterpolation (back-off) replace add-alpha on the subtask chain by an
// interpolated CPT, for every task i and predecessor s with n(i, s) counted transitions:
//   P(S_t = s2 | S_{t-1} = s, T_{t-1} = i) = lambda(s, i) n(i, s, s2) / n(i, s) + (1 - lambda(s, i)) u(s2 | i)
//   u(s2 | i) = (1 - g) n(i, ., s2) / n(i, ., .) + g G(s2),   G(s2) = (1 - a) n(., ., s2) / n + a / |S|
// u is the task's step distribution with a share g (global_share) of the global one, which keeps a share
// a (alpha) of the uniform, so no transition is impossible. Witten-Bell: lambda = n / (n + beta d(i, s)),
// d the number of distinct successors, beta = backoff_scale (1: Witten and Bell's own). Deleted
// interpolation: lambda per bucket of n (1, 2-3, 4-7, ...) fitted by EM on the training transitions each
// left out of its own counts (Jelinek and Mercer). A pair with n(i, s) = 0 is u alone. The first subtask
// is P(S_1 = s | i) = lambda_1 n(i, s) / n(i) + (1 - lambda_1) u(s | i), lambda_1 = n(i) / (n(i) + beta d).
// The task then persists: P(T_t = j | T_{t-1} = i, S_t) = (1 - sigma) [j = i] + sigma / (|T| - 1) [j != i]
// whatever S_t (sigma = switch_rate), so a (task, subtask) pair without counts never re-draws the task;
// a switch is the restart (TaskModel::restart = restart_rate). unknown_prior > 0 appends the background
// task `unknown`: the pooled transitions of all tasks with the same back-off to G mixed half and half
// with the uniform, prior unknown_prior (the known tasks share the rest). order = 2 adds the pair contexts
// of contexts.hpp on top (learn_contexts()).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

struct TrainingSequence {
  std::size_t task = 0;
  std::vector<std::uint32_t> subtasks;  // subtask indices in time order, normally ending with `nothing`
};

// kFixed: the same tied form with sigma = LearnOptions::switch_rate, not counted. (Add-alpha only.)
enum class TaskSwitching : unsigned char { kPerSubtask, kPooled, kFixed };
enum class Smoothing : unsigned char { kAddAlpha, kWittenBell, kDeletedInterpolation };
constexpr const char* to_string(Smoothing s) {
  return s == Smoothing::kAddAlpha ? "add_alpha" : s == Smoothing::kWittenBell ? "witten_bell" : "deleted_interpolation";
}

struct LearnOptions {
  double alpha = 0.001;           // add-alpha smoothing of every table (back-off: the uniform share), > 0
  Smoothing smoothing = Smoothing::kWittenBell;
  double backoff_scale = 1.0;     // Witten-Bell's beta, > 0
  double global_share = 0.05;     // g, [0, 1]
  TaskSwitching task_switching = TaskSwitching::kPerSubtask;
  // kFixed (add-alpha), and every back-off model: P(T_t != T_{t-1}) without a restart, [0, 1)
  double switch_rate = 0.0;
  double restart_rate = 0.0;      // TaskModel::restart, [0, 1)
  double unknown_prior = 0.0;     // > 0: the background task `unknown` with this prior, [0, 1)
  // Back-off only. 2: the subtask chain also conditions on the subtask before the previous one, where
  // training showed that pair followed by a step (contexts.hpp), lambda2 by Witten-Bell with beta =
  // context_scale; 1: first order (no pair contexts).
  unsigned order = 1;
  double context_scale = 1.0;     // > 0
  double object_confusion = 0.01;  // default observation channels (see LabelChannel)
  double action_confusion = 0.01;
};

// Witten-Bell's weight of the counts of a row with n transitions to d distinct successors.
inline double witten_bell_lambda(double n, double d, double beta) { return n > 0 ? n / (n + beta * d) : 0.0; }

// `model` comes with its vocabularies filled (names, subtask pairs, `nothing`); the tables are replaced
// (with unknown_prior > 0 the task `unknown` is appended; a task of that name already there is refused).
// The result uses sparse storage; convert_storage() gives the dense one.
Status learn_by_counting(std::span<const TrainingSequence> sequences, const LearnOptions& options,
                         TaskModel& model, std::string* detail = nullptr);

// The pair contexts of an order-2 chain over the order-1 tables already in `model` (learn_by_counting()
// calls it for order 2): per task i the trigram counts n(i, a, b, s2) of every pair (a, b) some training
// sequence showed followed by a step (a = start for the first subtask b), lambda2 = witten_bell_lambda(n(i, a, b), d(i, a, b), context_scale);
// the background task counts every task's trigrams. Replaces model.contexts.
Status learn_contexts(std::span<const TrainingSequence> sequences, const LearnOptions& options, TaskModel& model,
                      std::string* detail = nullptr);

// One labelled classifier output: what the thing really was, and what the classifier said.
struct LabelledOutput {
  std::uint32_t true_label = 0;
  std::uint32_t observed_label = 0;
};

// A confusion matrix learned by counting: P(observed = o | true = l) = (n(l, o) + a) / (n(l) + a·labels).
Status learn_label_channel(std::size_t labels, std::span<const LabelledOutput> outputs, double alpha,
                           LabelChannel& channel);

}  // namespace taskrec::dbn

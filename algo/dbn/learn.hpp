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

// kFixed: the same tied form with sigma = LearnOptions::switch_rate, not counted.
enum class TaskSwitching : unsigned char { kPerSubtask, kPooled, kFixed };

struct LearnOptions {
  double alpha = 0.001;           // add-alpha smoothing of every table, > 0
  TaskSwitching task_switching = TaskSwitching::kPerSubtask;
  double switch_rate = 0.0;  // kFixed: P(T_t != T_{t-1}), [0, 1)
  double object_confusion = 0.01;  // default observation channels (see LabelChannel)
  double action_confusion = 0.01;
};

// `model` comes with its vocabularies filled (names, subtask pairs, `nothing`); the tables are replaced.
// The result uses sparse storage; convert_storage() gives the dense one.
Status learn_by_counting(std::span<const TrainingSequence> sequences, const LearnOptions& options,
                         TaskModel& model, std::string* detail = nullptr);

// One labelled classifier output: what the thing really was, and what the classifier said.
struct LabelledOutput {
  std::uint32_t true_label = 0;
  std::uint32_t observed_label = 0;
};

// A confusion matrix learned by counting: P(observed = o | true = l) = (n(l, o) + a) / (n(l) + a·labels).
Status learn_label_channel(std::size_t labels, std::span<const LabelledOutput> outputs, double alpha,
                           LabelChannel& channel);

}  // namespace taskrec::dbn

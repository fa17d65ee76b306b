#include "algo/dbn/learn.hpp"

#include <algorithm>
#include <map>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

Status learn_by_counting(std::span<const TrainingSequence> sequences, const LearnOptions& options,
                         TaskModel& m, std::string* detail) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  const double a = options.alpha;
  auto fail = [&](Status st, const std::string& what) {
    if (detail) *detail = what;
    return st;
  };
  if (!(a > 0.0)) return fail(Status::kInvalidArgument, "alpha must be > 0");
  if (T == 0 || S == 0) return fail(Status::kInvalidArgument, "empty vocabulary");
  if (T > capacity::kMaxTasks || S > capacity::kMaxSubtasks) {
    return fail(Status::kCapacityExceeded, "vocabulary larger than algo/capacity.hpp allows");
  }

  std::vector<double> n_task(T, 0.0), n_first(S * T, 0.0), n_from(S * T, 0.0), n_into(S * T, 0.0);
  // Listed transition counts: (s, s2) -> count per task.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<double>> trans;
  for (const TrainingSequence& seq : sequences) {
    if (seq.task >= T) return fail(Status::kInvalidArgument, "a training sequence names a task out of range");
    if (seq.subtasks.empty()) return fail(Status::kInvalidArgument, "an empty training sequence");
    for (std::uint32_t s : seq.subtasks) {
      if (s >= S) return fail(Status::kInvalidArgument, "a training sequence names a subtask out of range");
    }
    const std::size_t i = seq.task;
    n_task[i] += 1.0;
    n_first[seq.subtasks[0] * T + i] += 1.0;
    for (std::size_t t = 1; t < seq.subtasks.size(); ++t) {
      const std::uint32_t s = seq.subtasks[t - 1], s2 = seq.subtasks[t];
      n_from[s * T + i] += 1.0;
      auto& row = trans[{s, s2}];
      if (row.empty()) row.assign(T, 0.0);
      row[i] += 1.0;
      n_into[s2 * T + i] += 1.0;
    }
  }
  const double N = static_cast<double>(sequences.size());
  m.task_prior.assign(T, 0.0);
  for (std::size_t i = 0; i < T; ++i) m.task_prior[i] = (n_task[i] + a) / (N + a * static_cast<double>(T));
  m.subtask_init.assign(S * T, 0.0);
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t i = 0; i < T; ++i)
      m.subtask_init[s * T + i] = (n_first[s * T + i] + a) / (n_task[i] + a * static_cast<double>(S));

  m.subtask_dense.clear();
  m.task_dense.clear();
  std::vector<ListedTransition> listed;
  listed.reserve(trans.size());
  for (const auto& [key, counts] : trans) {
    ListedTransition l{key.first, key.second, std::vector<double>(T, 0.0)};
    for (std::size_t i = 0; i < T; ++i) l.mass[i] = counts[i] / (n_from[key.first * T + i] + a * static_cast<double>(S));
    listed.push_back(std::move(l));
  }
  if (listed.size() > capacity::kMaxSuccessorEntries) {
    return fail(Status::kCapacityExceeded, "more listed transitions than kMaxSuccessorEntries");
  }
  // The backgrounds come out as a / (n + a|S|), give or take the single-precision rounding of the counts.
  set_listed_transitions(m, std::move(listed));

  // Every counted task transition stays in its task (one task per sequence): its mass is task_stay.
  m.task_background.assign(S * T, 0.0);
  m.task_stay.assign(S * T, 0.0);
  if (options.task_switching != TaskSwitching::kPerSubtask) {
    if (!(options.switch_rate >= 0.0 && options.switch_rate < 1.0)) {
      return fail(Status::kInvalidArgument, "switch_rate must be in [0, 1)");
    }
    double transitions = 0.0;
    for (double n : n_into) transitions += n;
    const double counted = a / (transitions + 2.0 * a);  // no switch is ever counted
    const double sigma = T < 2 ? 0.0 : options.task_switching == TaskSwitching::kPooled ? counted : options.switch_rate;
    const double other = T > 1 ? sigma / static_cast<double>(T - 1) : 0.0;
    for (std::size_t k = 0; k < S * T; ++k) {
      m.task_background[k] = other;                         // every j, the stay included ...
      m.task_stay[k] = 1.0 - sigma - other;                 // ... so staying adds the rest
    }
  } else {
    for (std::size_t k = 0; k < S * T; ++k) {
      const double denom = n_into[k] + a * static_cast<double>(T);
      m.task_background[k] = a / denom;
      m.task_stay[k] = n_into[k] / denom;
    }
  }
  m.task_entry_begin.assign(S + 1, 0);
  m.task_entry_from.clear();
  m.task_entry_to.clear();
  m.task_entry_value.clear();

  m.object_channel = LabelChannel{m.objects(), options.object_confusion, {}};
  m.action_channel = LabelChannel{m.actions(), options.action_confusion, {}};
  return m.validate(detail);
}

Status learn_label_channel(std::size_t labels, std::span<const LabelledOutput> outputs, double alpha,
                           LabelChannel& channel) {
  if (labels == 0 || !(alpha > 0.0)) return Status::kInvalidArgument;
  std::vector<double> counts(labels * labels, 0.0), rows(labels, 0.0);
  for (const LabelledOutput& o : outputs) {
    if (o.true_label >= labels || o.observed_label >= labels) return Status::kInvalidArgument;
    counts[o.true_label * labels + o.observed_label] += 1.0;
    rows[o.true_label] += 1.0;
  }
  channel.labels = labels;
  channel.confusion = 0.0;
  channel.matrix.assign(labels * labels, 0.0);
  for (std::size_t l = 0; l < labels; ++l)
    for (std::size_t o = 0; o < labels; ++o)
      channel.matrix[l * labels + o] = (counts[l * labels + o] + alpha) / (rows[l] + alpha * static_cast<double>(labels));
  return Status::kOk;
}

}  // namespace taskrec::dbn

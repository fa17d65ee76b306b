#include "algo/dbn/learn.hpp"

#include <algorithm>
#include <array>
#include <map>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

namespace {

// The counts both learners start from, per task i: sequences, first subtasks, transitions out of and
// into each subtask, and the listed transitions (s, s2) -> count per task.
struct Counts {
  std::size_t T, S;
  std::vector<double> n_task, n_first, n_from, n_into, n_dest;  // [i], [s * T + i] ..., [i]
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<double>> trans;
  Counts(std::size_t tasks, std::size_t subtasks)
      : T(tasks), S(subtasks), n_task(T, 0.0), n_first(S * T, 0.0), n_from(S * T, 0.0), n_into(S * T, 0.0),
        n_dest(T, 0.0) {}
  // Adds `seq` as a sequence of task i.
  void add(const TrainingSequence& seq, std::size_t i) {
    n_task[i] += 1.0;
    n_first[seq.subtasks[0] * T + i] += 1.0;
    for (std::size_t t = 1; t < seq.subtasks.size(); ++t) {
      const std::uint32_t s = seq.subtasks[t - 1], s2 = seq.subtasks[t];
      n_from[s * T + i] += 1.0;
      auto& row = trans[{s, s2}];
      if (row.empty()) row.assign(T, 0.0);
      row[i] += 1.0;
      n_into[s2 * T + i] += 1.0;
      n_dest[i] += 1.0;
    }
  }
};

// Why a training sequence cannot be learned from, or null.
const char* bad_sequence(const TrainingSequence& seq, std::size_t tasks, std::size_t subtasks) {
  if (seq.task >= tasks) return "a training sequence names a task out of range";
  if (seq.subtasks.empty()) return "an empty training sequence";
  for (std::uint32_t s : seq.subtasks)
    if (s >= subtasks) return "a training sequence names a subtask out of range";
  return nullptr;
}

Status learn_add_alpha(std::span<const TrainingSequence> sequences, const LearnOptions& options, TaskModel& m,
                       std::string* detail) {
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

  Counts c(T, S);
  for (const TrainingSequence& seq : sequences) {
    if (const char* why = bad_sequence(seq, T, S)) return fail(Status::kInvalidArgument, why);
    c.add(seq, seq.task);
  }
  const auto& n_task = c.n_task;
  const auto& n_first = c.n_first;
  const auto& n_from = c.n_from;
  const auto& n_into = c.n_into;
  const auto& trans = c.trans;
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

  m.subtask_backoff.clear();
  m.restart = 0.0;
  m.unknown = -1;
  m.object_channel = LabelChannel{m.objects(), options.object_confusion, {}};
  m.action_channel = LabelChannel{m.actions(), options.action_confusion, {}};
  return m.validate(detail);
}

// The bucket of a row count for deleted interpolation: 1, 2-3, 4-7, ... (the last open-ended).
constexpr std::size_t kBuckets = 12;
std::size_t bucket_of(double n) {
  std::size_t b = 0;
  for (double limit = 2.0; n >= limit && b + 1 < kBuckets; limit *= 2.0) ++b;
  return b;
}

// One training transition (task i, s -> s2) with the counts it is left out of.
struct Occurrence {
  double c;       // n(i, s, s2)
  double n;       // n(i, s)
  double u_left;  // u(s2 | i) with this occurrence left out
};

// Deleted interpolation: lambda per bucket of the row count, by EM over the transitions each left out of
// its own counts (a row of one transition left out has no counts and tells nothing: skipped).
std::array<double, kBuckets> deleted_interpolation(const std::vector<Occurrence>& occ) {
  std::array<double, kBuckets> lambda;
  lambda.fill(0.5);
  for (int iteration = 0; iteration < 40; ++iteration) {
    std::array<double, kBuckets> sum{}, count{};
    for (const Occurrence& o : occ) {
      if (o.n < 2.0) continue;
      const std::size_t b = bucket_of(o.n - 1.0);
      const double pb = (o.c - 1.0) / (o.n - 1.0), pu = o.u_left;
      const double l = lambda[b];
      const double mix = l * pb + (1.0 - l) * pu;
      sum[b] += mix > 0.0 ? l * pb / mix : 0.0;
      count[b] += 1.0;
    }
    for (std::size_t b = 0; b < kBuckets; ++b) lambda[b] = count[b] > 0 ? std::clamp(sum[b] / count[b], 0.0, 0.999999) : (b ? lambda[b - 1] : 0.5);
  }
  return lambda;
}

Status learn_backoff(std::span<const TrainingSequence> sequences, const LearnOptions& o, TaskModel& m,
                     std::string* detail) {
  auto fail = [&](Status st, const std::string& what) {
    if (detail) *detail = what;
    return st;
  };
  if (!(o.alpha > 0.0 && o.alpha <= 1.0)) return fail(Status::kInvalidArgument, "alpha (the uniform share) must be in (0, 1]");
  if (!(o.backoff_scale > 0.0)) return fail(Status::kInvalidArgument, "backoff_scale must be > 0");
  if (!(o.global_share >= 0.0 && o.global_share <= 1.0)) return fail(Status::kInvalidArgument, "global_share must be in [0, 1]");
  if (!(o.switch_rate >= 0.0 && o.switch_rate < 1.0)) return fail(Status::kInvalidArgument, "switch_rate must be in [0, 1)");
  if (!(o.restart_rate >= 0.0 && o.restart_rate < 1.0)) return fail(Status::kInvalidArgument, "restart_rate must be in [0, 1)");
  if (!(o.unknown_prior >= 0.0 && o.unknown_prior < 1.0)) return fail(Status::kInvalidArgument, "unknown_prior must be in [0, 1)");
  const std::size_t known = m.tasks();
  if (known == 0 || m.subtasks() == 0) return fail(Status::kInvalidArgument, "empty vocabulary");
  const bool with_unknown = o.unknown_prior > 0.0;
  if (with_unknown) {
    for (const std::string& n : m.task_names)
      if (n == "unknown") return fail(Status::kInvalidArgument, "a task is named `unknown`, the background task's name");
    m.task_names.push_back("unknown");
  }
  const std::size_t T = m.tasks(), S = m.subtasks();
  if (T > capacity::kMaxTasks || S > capacity::kMaxSubtasks) {
    return fail(Status::kCapacityExceeded, "vocabulary larger than algo/capacity.hpp allows");
  }
  const double dS = static_cast<double>(S);
  // Counts per task; the background task (index known) gets every task's.
  Counts c(T, S);
  for (const TrainingSequence& seq : sequences) {
    if (const char* why = bad_sequence(seq, known, S)) return fail(Status::kInvalidArgument, why);
    c.add(seq, seq.task);
    if (with_unknown) c.add(seq, known);  // the background task counts every task's sequences
  }
  const auto& n_task = c.n_task;
  const auto& n_first = c.n_first;
  const auto& n_from = c.n_from;
  const auto& n_into = c.n_into;
  const auto& n_dest = c.n_dest;
  const auto& trans = c.trans;
  // The global step distribution G and the per-task back-off u (the shape is |S| u).
  double all = 0.0;
  std::vector<double> global(S, 0.0);
  for (std::size_t s2 = 0; s2 < S; ++s2)
    for (std::size_t i = 0; i < known; ++i) {
      global[s2] += n_into[s2 * T + i];
      all += n_into[s2 * T + i];
    }
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    global[s2] = all > 0 ? (1.0 - o.alpha) * global[s2] / all + o.alpha / dS : 1.0 / dS;
  }
  // The background task: the global distribution mixed half and half with the uniform.
  constexpr double kUnknownUniform = 0.5;
  auto backoff_of = [&](std::size_t s2, std::size_t i, double leave_out) {
    const double g = i == known && with_unknown ? 1.0 : o.global_share;
    const double G = i == known && with_unknown ? (1.0 - kUnknownUniform) * global[s2] + kUnknownUniform / dS : global[s2];
    const double own = n_dest[i] - leave_out > 0 ? (n_into[s2 * T + i] - leave_out) / (n_dest[i] - leave_out) : G;
    return (1.0 - g) * own + g * G;
  };
  m.subtask_backoff.assign(S * T, 0.0);
  for (std::size_t s2 = 0; s2 < S; ++s2)
    for (std::size_t i = 0; i < T; ++i) m.subtask_backoff[s2 * T + i] = dS * backoff_of(s2, i, 0.0);
  // lambda per row.
  std::vector<double> distinct(S * T, 0.0);
  for (const auto& [key, counts] : trans)
    for (std::size_t i = 0; i < T; ++i) distinct[key.first * T + i] += counts[i] > 0 ? 1.0 : 0.0;
  std::vector<double> lambda(S * T, 0.0);
  if (o.smoothing == Smoothing::kDeletedInterpolation) {
    std::vector<Occurrence> occ;
    for (const auto& [key, counts] : trans)
      for (std::size_t i = 0; i < T; ++i)
        for (double k = 0; k < counts[i]; k += 1.0) {
          occ.push_back({counts[i], n_from[key.first * T + i], backoff_of(key.second, i, 1.0)});
        }
    const auto by_bucket = deleted_interpolation(occ);
    for (std::size_t k = 0; k < S * T; ++k) lambda[k] = n_from[k] > 0 ? by_bucket[bucket_of(n_from[k])] : 0.0;
  } else {
    for (std::size_t k = 0; k < S * T; ++k) lambda[k] = witten_bell_lambda(n_from[k], distinct[k], o.backoff_scale);
  }
  std::vector<ListedTransition> listed;
  listed.reserve(trans.size());
  for (const auto& [key, counts] : trans) {
    ListedTransition l{key.first, key.second, std::vector<double>(T, 0.0)};
    for (std::size_t i = 0; i < T; ++i) {
      const std::size_t k = key.first * T + i;
      l.mass[i] = n_from[k] > 0 ? lambda[k] * counts[i] / n_from[k] : 0.0;
    }
    listed.push_back(std::move(l));
  }
  if (listed.size() > capacity::kMaxSuccessorEntries) {
    return fail(Status::kCapacityExceeded, "more listed transitions than kMaxSuccessorEntries");
  }
  m.subtask_dense.clear();
  m.task_dense.clear();
  // Each background becomes (1 - lambda) / |S| (from the stored listed masses), times the shape.
  set_listed_transitions(m, std::move(listed));

  // Priors: the known tasks by add-alpha, sharing 1 - unknown_prior; P(S_1 | T) backed off to u.
  const double N = static_cast<double>(sequences.size());
  m.task_prior.assign(T, 0.0);
  for (std::size_t i = 0; i < known; ++i) {
    m.task_prior[i] = (1.0 - o.unknown_prior) * (n_task[i] + o.alpha) / (N + o.alpha * static_cast<double>(known));
  }
  if (with_unknown) m.task_prior[known] = o.unknown_prior;
  std::vector<double> first_distinct(T, 0.0);
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t i = 0; i < T; ++i) first_distinct[i] += n_first[s * T + i] > 0 ? 1.0 : 0.0;
  m.subtask_init.assign(S * T, 0.0);
  for (std::size_t i = 0; i < T; ++i) {
    const double l1 = witten_bell_lambda(n_task[i], first_distinct[i], o.backoff_scale);
    for (std::size_t s = 0; s < S; ++s) {
      const double counted = n_task[i] > 0 ? n_first[s * T + i] / n_task[i] : 0.0;
      m.subtask_init[s * T + i] = l1 * counted + (1.0 - l1) * m.subtask_backoff[s * T + i] / dS;
    }
  }
  // The task persists; a switch is a restart.
  const double sigma = T < 2 ? 0.0 : o.switch_rate;
  const double other = T > 1 ? sigma / static_cast<double>(T - 1) : 0.0;
  m.task_background.assign(S * T, other);
  m.task_stay.assign(S * T, 1.0 - sigma - other);
  m.task_entry_begin.assign(S + 1, 0);
  m.task_entry_from.clear();
  m.task_entry_to.clear();
  m.task_entry_value.clear();
  m.restart = o.restart_rate;
  m.unknown = with_unknown ? static_cast<long>(known) : -1;
  m.object_channel = LabelChannel{m.objects(), o.object_confusion, {}};
  m.action_channel = LabelChannel{m.actions(), o.action_confusion, {}};
  return m.validate(detail);
}

}  // namespace

Status learn_by_counting(std::span<const TrainingSequence> sequences, const LearnOptions& options, TaskModel& m,
                         std::string* detail) {
  m.contexts = SubtaskContexts{};
  if (options.smoothing == Smoothing::kAddAlpha) return learn_add_alpha(sequences, options, m, detail);
  if (options.order != 1 && options.order != 2) {
    if (detail) *detail = "order must be 1 or 2";
    return Status::kInvalidArgument;
  }
  if (Status st = learn_backoff(sequences, options, m, detail); st != Status::kOk || options.order == 1) return st;
  return learn_contexts(sequences, options, m, detail);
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

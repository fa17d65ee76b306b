#include "algo/dbn/task_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

double LabelChannel::probability(std::size_t true_label, std::size_t observed) const {
  if (!matrix.empty()) return matrix[true_label * labels + observed];
  if (labels <= 1) return 1.0;
  return true_label == observed ? 1.0 - confusion : confusion / static_cast<double>(labels - 1);
}

void LabelChannel::likelihood(const double* evidence, double* out) const {
  if (!matrix.empty()) {
    for (std::size_t l = 0; l < labels; ++l) {
      const double* row = &matrix[l * labels];
      double sum = 0.0;
      for (std::size_t o = 0; o < labels; ++o) sum += row[o] * evidence[o];
      out[l] = sum;
    }
    return;
  }
  double total = 0.0;
  for (std::size_t o = 0; o < labels; ++o) total += evidence[o];
  if (labels <= 1) {
    if (labels == 1) out[0] = total;
    return;
  }
  const double off = confusion / static_cast<double>(labels - 1);
  for (std::size_t l = 0; l < labels; ++l) {
    out[l] = (1.0 - confusion) * evidence[l] + off * (total - evidence[l]);
  }
}

double TaskModel::subtask_transition(std::size_t i, std::size_t s, std::size_t s2) const {
  const std::size_t T = tasks(), S = subtasks();
  if (storage == Storage::kDense) return subtask_dense[(s2 * S + s) * T + i];
  double p = subtask_background[s * T + i] * (subtask_backoff.empty() ? 1.0 : subtask_backoff[s2 * T + i]);
  for (std::uint32_t k = listed_begin[s2]; k < listed_begin[s2 + 1]; ++k) {
    if (listed_from[k] == s) p += listed_value[std::size_t{k} * T + i];
  }
  return p;
}

double TaskModel::task_transition(std::size_t i, std::size_t s2, std::size_t j) const {
  const std::size_t T = tasks();
  if (storage == Storage::kDense) return task_dense[(s2 * T + i) * T + j];
  double p = task_background[s2 * T + i] + (i == j ? task_stay[s2 * T + i] : 0.0);
  for (std::uint32_t k = task_entry_begin[s2]; k < task_entry_begin[s2 + 1]; ++k) {
    if (task_entry_from[k] == i && task_entry_to[k] == j) p += task_entry_value[k];
  }
  return p;
}

double TaskModel::restart_target(std::size_t i, std::size_t j) const {
  if (i == j || tasks() < 2 || !(task_prior[i] < 1.0)) return 0.0;
  return task_prior[j] / (1.0 - task_prior[i]);
}

double TaskModel::joint_transition(std::size_t i, std::size_t s, std::size_t j, std::size_t s2) const {
  const double stay = subtask_transition(i, s, s2) * task_transition(i, s2, j);
  if (restart <= 0.0) return stay;
  return (1.0 - restart) * stay + restart * restart_target(i, j) * subtask_init[s2 * tasks() + j];
}

std::string TaskModel::subtask_name(std::size_t s) const {
  if (s == nothing) return "nothing";
  return action_names[subtask_action[s]] + " " + object_names[subtask_object[s]];
}

long TaskModel::find_subtask(std::size_t action, std::size_t object) const {
  for (std::size_t s = 0; s < subtasks(); ++s) {
    if (subtask_action[s] == action && subtask_object[s] == object) return static_cast<long>(s);
  }
  return -1;
}

namespace {

constexpr double kSumTolerance = 1e-9;

Status fail(std::string* detail, Status status, const std::string& what) {
  if (detail) *detail = what;
  return status;
}

bool bad_probability(double p) { return !std::isfinite(p) || p < 0.0 || p > 1.0 + kSumTolerance; }

std::string num(std::size_t v) { return std::to_string(v); }

}  // namespace

Status TaskModel::validate(std::string* detail) const {
  using namespace capacity;
  const std::size_t T = tasks(), S = subtasks(), O = objects(), A = actions();
  if (T == 0 || S == 0 || O == 0 || A == 0) {
    return fail(detail, Status::kInvalidArgument, "a model needs at least one task, subtask, object, action");
  }
  if (T > kMaxTasks) return fail(detail, Status::kCapacityExceeded, num(T) + " tasks > kMaxTasks " + num(kMaxTasks));
  if (S > kMaxSubtasks)
    return fail(detail, Status::kCapacityExceeded, num(S) + " subtasks > kMaxSubtasks " + num(kMaxSubtasks));
  if (O > kMaxObjects)
    return fail(detail, Status::kCapacityExceeded, num(O) + " objects > kMaxObjects " + num(kMaxObjects));
  if (A > kMaxActions)
    return fail(detail, Status::kCapacityExceeded, num(A) + " actions > kMaxActions " + num(kMaxActions));
  if (subtask_object.size() != S) return fail(detail, Status::kInvalidArgument, "subtask_object size");
  if (nothing >= S) return fail(detail, Status::kInvalidArgument, "no `nothing` subtask");
  for (std::size_t s = 0; s < S; ++s) {
    if (subtask_action[s] >= A || subtask_object[s] >= O) {
      return fail(detail, Status::kInvalidArgument, "subtask " + num(s) + " names a label out of range");
    }
  }
  if (task_prior.size() != T || subtask_init.size() != S * T) {
    return fail(detail, Status::kInvalidArgument, "prior tables do not match the vocabularies");
  }
  auto check_sum = [&](double sum, const std::string& what) {
    return std::fabs(sum - 1.0) <= kSumTolerance ? Status::kOk
                                                 : fail(detail, Status::kNotNormalised, what + " sums to " +
                                                                                           std::to_string(sum));
  };
  double prior_sum = 0.0;
  for (double p : task_prior) {
    if (bad_probability(p)) return fail(detail, Status::kInvalidArgument, "P(T1) has a value outside [0, 1]");
    prior_sum += p;
  }
  if (Status st = check_sum(prior_sum, "P(T1)"); st != Status::kOk) return st;
  for (std::size_t i = 0; i < T; ++i) {
    double sum = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
      if (bad_probability(subtask_init[s * T + i])) return fail(detail, Status::kInvalidArgument, "P(S1|T1) value");
      sum += subtask_init[s * T + i];
    }
    if (Status st = check_sum(sum, "P(S1 | T1=" + task_names[i] + ")"); st != Status::kOk) return st;
  }
  if (storage == Storage::kDense) {
    if (precision == Precision::kSingle) {
      return fail(detail, Status::kInvalidArgument, "single precision needs sparse storage");
    }
    if (subtask_dense.size() != T * S * S || task_dense.size() != T * T * S) {
      return fail(detail, Status::kInvalidArgument, "dense tables do not match the vocabularies");
    }
  } else {
    if (subtask_background.size() != S * T || listed_begin.size() != S + 1 ||
        listed_from.size() != listed_begin[S] || listed_value.size() != listed_from.size() * T ||
        task_background.size() != S * T || task_stay.size() != S * T || task_entry_begin.size() != S + 1 ||
        task_entry_from.size() != task_entry_begin[S] || task_entry_to.size() != task_entry_begin[S] ||
        task_entry_value.size() != task_entry_begin[S]) {
      return fail(detail, Status::kInvalidArgument, "sparse tables do not match the vocabularies");
    }
    if (precision == Precision::kSingle) {
      const std::size_t n = task_entry_from.size();
      if (single.subtask_background.size() != S * T || single.task_background.size() != S * T ||
          single.task_stay.size() != S * T || single.task_entry_from.size() != n || single.task_entry_to.size() != n ||
          single.task_entry_value.size() != n) {
        return fail(detail, Status::kInvalidArgument, "single-precision tables do not match (set_precision())");
      }
    }
    if (!subtask_backoff.empty()) {
      if (subtask_backoff.size() != S * T) return fail(detail, Status::kInvalidArgument, "back-off shape size");
      std::vector<double> shape_sum(T, 0.0);
      for (std::size_t k = 0; k < S * T; ++k) {
        if (!(subtask_backoff[k] >= 0.0)) return fail(detail, Status::kInvalidArgument, "a back-off value below 0");
        shape_sum[k % T] += subtask_backoff[k];
      }
      for (std::size_t i = 0; i < T; ++i) {
        if (std::fabs(shape_sum[i] / static_cast<double>(S) - 1.0) > 1e-9) {
          return fail(detail, Status::kInvalidArgument, "the back-off distribution of " + task_names[i] + " does not sum to 1");
        }
      }
      if (precision == Precision::kSingle && single.subtask_backoff.size() != S * T) {
        return fail(detail, Status::kInvalidArgument, "single-precision tables do not match (set_precision())");
      }
    }
    if (listed_from.size() > kMaxSuccessorEntries) {
      return fail(detail, Status::kCapacityExceeded,
                  num(listed_from.size()) + " listed transitions > kMaxSuccessorEntries " + num(kMaxSuccessorEntries));
    }
    for (std::size_t k = 0; k < listed_from.size(); ++k) {
      if (listed_from[k] >= S) return fail(detail, Status::kInvalidArgument, "a listed transition out of range");
    }
    for (std::size_t k = 0; k < task_entry_from.size(); ++k) {
      if (task_entry_from[k] >= T || task_entry_to[k] >= T || task_entry_from[k] == task_entry_to[k]) {
        return fail(detail, Status::kInvalidArgument, "a task switch entry out of range or not a switch");
      }
    }
  }
  // Row sums: dense by summing the table, sparse as |S|·background plus the listed mass of the row.
  std::vector<double> subtask_rows(S * T, 0.0), task_rows(S * T, 0.0);  // [s * T + i], [s2 * T + i]
  if (storage == Storage::kDense) {
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t s2 = 0; s2 < S; ++s2)
        for (std::size_t i = 0; i < T; ++i) {
          const double p = subtask_dense[(s2 * S + s) * T + i];
          if (bad_probability(p)) return fail(detail, Status::kInvalidArgument, "P(S|S',T') value outside [0, 1]");
          subtask_rows[s * T + i] += p;
        }
    for (std::size_t k = 0; k < S * T; ++k)
      for (std::size_t j = 0; j < T; ++j) {
        const double p = task_dense[k * T + j];
        if (bad_probability(p)) return fail(detail, Status::kInvalidArgument, "P(T|T',S) value outside [0, 1]");
        task_rows[k] += p;
      }
  } else {
    for (std::size_t k = 0; k < S * T; ++k) {
      if (bad_probability(subtask_background[k]) || bad_probability(task_background[k]) ||
          bad_probability(task_stay[k])) {
        return fail(detail, Status::kInvalidArgument, "a background value outside [0, 1]");
      }
      subtask_rows[k] = static_cast<double>(S) * subtask_background[k];
      task_rows[k] = static_cast<double>(T) * task_background[k] + task_stay[k];
    }
    for (std::size_t k = 0; k < listed_from.size(); ++k)
      for (std::size_t i = 0; i < T; ++i) {
        const double v = listed_value[k * T + i];
        if (bad_probability(v)) return fail(detail, Status::kInvalidArgument, "a listed transition outside [0, 1]");
        subtask_rows[listed_from[k] * T + i] += v;
      }
    for (std::size_t s2 = 0; s2 < S; ++s2)
      for (std::uint32_t k = task_entry_begin[s2]; k < task_entry_begin[s2 + 1]; ++k) {
        if (bad_probability(task_entry_value[k])) return fail(detail, Status::kInvalidArgument, "a task entry outside [0, 1]");
        task_rows[s2 * T + task_entry_from[k]] += task_entry_value[k];
      }
  }
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t i = 0; i < T; ++i) {
      if (Status st = check_sum(subtask_rows[s * T + i],
                                "P(S_t | S_{t-1}=" + subtask_name(s) + ", T_{t-1}=" + task_names[i] + ")");
          st != Status::kOk) {
        return st;
      }
      if (Status st = check_sum(task_rows[s * T + i], "P(T_t | T_{t-1}=" + task_names[i] + ", S_t=" + subtask_name(s) + ")");
          st != Status::kOk) {
        return st;
      }
    }
  if (!(restart >= 0.0 && restart < 1.0)) return fail(detail, Status::kInvalidArgument, "restart outside [0, 1)");
  if (unknown >= static_cast<long>(T)) return fail(detail, Status::kInvalidArgument, "unknown task out of range");
  if (Status st = validate_contexts(*this, detail); st != Status::kOk) return st;
  for (const LabelChannel* ch : {&object_channel, &action_channel}) {
    const bool is_object = ch == &object_channel;
    if (ch->labels != (is_object ? O : A)) {
      return fail(detail, Status::kInvalidArgument, "observation channel size does not match the vocabulary");
    }
    if (!ch->matrix.empty()) {
      if (ch->matrix.size() != ch->labels * ch->labels) {
        return fail(detail, Status::kInvalidArgument, "observation matrix size");
      }
      for (std::size_t l = 0; l < ch->labels; ++l) {
        double sum = 0.0;
        for (std::size_t o = 0; o < ch->labels; ++o) sum += ch->matrix[l * ch->labels + o];
        if (Status st = check_sum(sum, is_object ? "P(O | object)" : "P(A | action)"); st != Status::kOk) return st;
      }
    } else if (!(ch->confusion >= 0.0 && ch->confusion < 1.0)) {
      return fail(detail, Status::kInvalidArgument, "observation confusion outside [0, 1)");
    }
  }
  return Status::kOk;
}

Status convert_storage(TaskModel& m, Storage to) {
  if (m.storage == to) return Status::kOk;
  const std::size_t T = m.tasks(), S = m.subtasks();
  if (to == Storage::kDense) {
    if (T * S * S > capacity::kMaxDenseEntries) return Status::kCapacityExceeded;
    std::vector<double> sd(T * S * S), td(T * T * S);
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t s2 = 0; s2 < S; ++s2)
        for (std::size_t i = 0; i < T; ++i) sd[(s2 * S + s) * T + i] = m.subtask_transition(i, s, s2);
    for (std::size_t s2 = 0; s2 < S; ++s2)
      for (std::size_t i = 0; i < T; ++i)
        for (std::size_t j = 0; j < T; ++j) td[(s2 * T + i) * T + j] = m.task_transition(i, s2, j);
    m.subtask_dense = std::move(sd);
    m.task_dense = std::move(td);
    m.subtask_background.clear();
    m.subtask_backoff.clear();
    m.listed_begin.clear();
    m.listed_from.clear();
    m.listed_value.clear();
    m.task_background.clear();
    m.task_stay.clear();
    m.task_entry_begin.clear();
    m.task_entry_from.clear();
    m.task_entry_to.clear();
    m.task_entry_value.clear();
    m.storage = Storage::kDense;
    set_precision(m, Precision::kDouble);  // dense has no single-precision step
    return Status::kOk;
  }
  // Dense to sparse: each row's background is its smallest value; columns above it are listed.
  std::vector<double> lowest(S * T, 1.0);
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t s2 = 0; s2 < S; ++s2)
      for (std::size_t i = 0; i < T; ++i) lowest[s * T + i] = std::min(lowest[s * T + i], m.subtask_dense[(s2 * S + s) * T + i]);
  std::vector<ListedTransition> listed;
  for (std::size_t s = 0; s < S; ++s) {
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      ListedTransition l{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s2), std::vector<double>(T)};
      bool any = false;
      for (std::size_t i = 0; i < T; ++i) {
        l.mass[i] = m.subtask_dense[(s2 * S + s) * T + i] - lowest[s * T + i];
        any |= l.mass[i] > 0.0;
      }
      if (any) listed.push_back(std::move(l));
    }
  }
  std::vector<double> tb(S * T), stay(S * T), tv;
  std::vector<std::uint32_t> tbegin(S + 1, 0);
  std::vector<std::uint16_t> from, dest;
  for (std::size_t s2 = 0; s2 < S; ++s2) {
    for (std::size_t i = 0; i < T; ++i) {
      const double* row = &m.task_dense[(s2 * T + i) * T];
      const double lo = *std::min_element(row, row + T);
      tb[s2 * T + i] = lo;
      stay[s2 * T + i] = row[i] - lo;
      for (std::size_t j = 0; j < T; ++j) {
        if (j != i && row[j] > lo) {
          from.push_back(static_cast<std::uint16_t>(i));
          dest.push_back(static_cast<std::uint16_t>(j));
          tv.push_back(row[j] - lo);
        }
      }
    }
    tbegin[s2 + 1] = static_cast<std::uint32_t>(from.size());
  }
  m.task_background = std::move(tb);
  m.task_stay = std::move(stay);
  m.task_entry_begin = std::move(tbegin);
  m.task_entry_from = std::move(from);
  m.task_entry_to = std::move(dest);
  m.task_entry_value = std::move(tv);
  m.subtask_dense.clear();
  m.task_dense.clear();
  m.subtask_backoff.clear();  // the lowest value of each row is its background: uniform
  set_listed_transitions(m, std::move(listed));
  return Status::kOk;
}

Status set_precision(TaskModel& m, Precision p) {
  static_assert(capacity::kMaxTasks <= 256, "SingleTables holds task indices in 8 bits");
  m.single = SingleTables{};
  m.precision = Precision::kDouble;
  if (p == Precision::kDouble) return Status::kOk;
  if (m.storage != Storage::kSparse) return Status::kInvalidArgument;
  auto to_float = [](const std::vector<double>& v) { return AlignedVector<float>(v.begin(), v.end()); };
  m.single.subtask_background = to_float(m.subtask_background);
  m.single.task_background = to_float(m.task_background);
  m.single.task_stay = to_float(m.task_stay);
  m.single.subtask_backoff = to_float(m.subtask_backoff);
  m.single.task_entry_value.assign(m.task_entry_value.begin(), m.task_entry_value.end());
  m.single.task_entry_from.assign(m.task_entry_from.begin(), m.task_entry_from.end());
  m.single.task_entry_to.assign(m.task_entry_to.begin(), m.task_entry_to.end());
  m.precision = Precision::kSingle;
  return Status::kOk;
}

Precision preferred_precision(const TaskModel& m) {
  return m.storage == Storage::kSparse && m.tasks() * m.subtasks() >= capacity::kSinglePrecisionStates
             ? Precision::kSingle
             : Precision::kDouble;
}

void set_listed_transitions(TaskModel& m, std::vector<ListedTransition> listed) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::sort(listed.begin(), listed.end(),
            [](const ListedTransition& a, const ListedTransition& b) { return a.to != b.to ? a.to < b.to : a.from < b.from; });
  m.storage = Storage::kSparse;
  m.listed_begin.assign(S + 1, 0);
  m.listed_from.clear();
  m.listed_value.clear();
  std::vector<double> mass(S * T, 0.0);
  for (const ListedTransition& l : listed) {
    m.listed_from.push_back(l.from);
    m.listed_begin[l.to + 1] += 1;
    for (std::size_t i = 0; i < T; ++i) {
      const float v = static_cast<float>(l.mass[i]);
      m.listed_value.push_back(v);
      mass[l.from * T + i] += v;
    }
  }
  for (std::size_t s = 0; s < S; ++s) m.listed_begin[s + 1] += m.listed_begin[s];
  m.subtask_background.assign(S * T, 0.0);
  for (std::size_t k = 0; k < S * T; ++k) m.subtask_background[k] = std::max(0.0, 1.0 - mass[k]) / static_cast<double>(S);
  if (m.precision == Precision::kSingle) set_precision(m, Precision::kSingle);
}

Storage preferred_storage(const TaskModel& m) {
  const std::size_t S = m.subtasks(), T = m.tasks();
  if (T * S * S > capacity::kMaxDenseEntries) return Storage::kSparse;
  // A sparse step touches every background plus the listed entries; dense touches all |S|^2 columns.
  // Sparse wins while fewer than half of the columns are listed.
  std::size_t listed = 0;
  if (m.storage == Storage::kSparse) {
    listed = m.listed_from.size();
  } else {
    for (std::size_t s = 0; s < S; ++s) {
      double lo = 1.0;
      for (std::size_t s2 = 0; s2 < S; ++s2) lo = std::min(lo, m.subtask_dense[(s2 * S + s) * T]);
      for (std::size_t s2 = 0; s2 < S; ++s2) listed += m.subtask_dense[(s2 * S + s) * T] > lo;
    }
  }
  return listed * 2 < S * S ? Storage::kSparse : Storage::kDense;
}

}  // namespace taskrec::dbn

#include "algo/dbn/contexts.hpp"

#include <algorithm>
#include <cmath>

#include "algo/capacity.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

std::size_t context_count(const TaskModel& m) { return m.subtasks() + m.contexts.pairs(); }

std::size_t context_sub(const TaskModel& m, std::size_t c) {
  const std::size_t S = m.subtasks();
  return c < S ? c : m.contexts.second[c - S];
}

long find_pair_context(const TaskModel& m, std::size_t a, std::size_t b) {
  const SubtaskContexts& x = m.contexts;
  // Binary search over the pairs sorted by (first, second).
  std::size_t lo = 0, hi = x.pairs();
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (x.first[mid] < a || (x.first[mid] == a && x.second[mid] < b)) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo < x.pairs() && x.first[lo] == a && x.second[lo] == b) return static_cast<long>(m.subtasks() + lo);
  return -1;
}

std::size_t next_context(const TaskModel& m, std::size_t c, std::size_t s2) {
  const long pair = find_pair_context(m, context_sub(m, c), s2);
  return pair >= 0 ? static_cast<std::size_t>(pair) : s2;
}

std::size_t initial_context(const TaskModel& m, std::size_t s) {
  const long pair = find_pair_context(m, m.subtasks(), s);
  return pair >= 0 ? static_cast<std::size_t>(pair) : s;
}

double context_transition(const TaskModel& m, std::size_t i, std::size_t c, std::size_t s2) {
  const std::size_t S = m.subtasks(), T = m.tasks();
  const double order1 = m.subtask_transition(i, context_sub(m, c), s2);
  if (c < S) return order1;
  const std::size_t k = c - S;
  const SubtaskContexts& x = m.contexts;
  double p = x.keep[k * T + i] * order1;
  for (std::uint32_t e = x.listed_begin[k]; e < x.listed_begin[k + 1]; ++e) {
    if (x.listed_to[e] == s2) p += x.listed_value[std::size_t{e} * T + i];
  }
  return p;
}

std::string context_name(const TaskModel& m, std::size_t c) {
  const std::size_t S = m.subtasks();
  if (c < S) return m.subtask_name(c);
  const std::size_t a = m.contexts.first[c - S];
  return (a == S ? std::string("start") : m.subtask_name(a)) + " > " + m.subtask_name(m.contexts.second[c - S]);
}

namespace {

Status fail(std::string* detail, const std::string& what, Status status = Status::kInvalidArgument) {
  if (detail) *detail = "contexts: " + what;
  return status;
}

}  // namespace

Status validate_contexts(const TaskModel& m, std::string* detail) {
  const SubtaskContexts& x = m.contexts;
  const std::size_t S = m.subtasks(), T = m.tasks(), P = x.pairs();
  if (P == 0) {
    if (!x.second.empty() || !x.keep.empty() || !x.listed_to.empty() || !x.listed_value.empty() ||
        x.listed_begin.size() > 1) {
      return fail(detail, "tables without pair contexts");
    }
    return Status::kOk;
  }
  if (P > capacity::kMaxPairContexts) {
    return fail(detail, std::to_string(P) + " pair contexts > kMaxPairContexts " +
                            std::to_string(capacity::kMaxPairContexts), Status::kCapacityExceeded);
  }
  if (x.second.size() != P || x.keep.size() != P * T || x.listed_begin.size() != P + 1 || x.listed_begin[0] != 0) {
    return fail(detail, "table sizes do not match the pair contexts");
  }
  const std::size_t E = x.listed_to.size();
  if (E > capacity::kMaxContextEntries) {
    return fail(detail, std::to_string(E) + " listed successors > kMaxContextEntries " +
                            std::to_string(capacity::kMaxContextEntries), Status::kCapacityExceeded);
  }
  if (x.listed_begin[P] != E || x.listed_value.size() != E * T) return fail(detail, "listed successor sizes");
  for (std::size_t k = 0; k < P; ++k) {
    if (x.first[k] > S || x.second[k] >= S) return fail(detail, "pair context " + std::to_string(k) + " names a subtask out of range");
    if (k > 0 && !(x.first[k - 1] < x.first[k] || (x.first[k - 1] == x.first[k] && x.second[k - 1] < x.second[k]))) {
      return fail(detail, "pair contexts not sorted, or one twice, at " + std::to_string(k));
    }
    if (x.listed_begin[k + 1] < x.listed_begin[k]) return fail(detail, "listed_begin decreases at " + std::to_string(k));
    for (std::uint32_t e = x.listed_begin[k]; e < x.listed_begin[k + 1]; ++e) {
      if (x.listed_to[e] >= S) return fail(detail, "a listed successor out of range");
    }
  }
  for (std::size_t k = 0; k < P; ++k) {
    for (std::size_t i = 0; i < T; ++i) {
      const double keep = x.keep[k * T + i];
      if (!std::isfinite(keep) || keep < 0.0 || keep > 1.0) return fail(detail, "keep outside [0, 1]");
      double sum = keep;  // the order-1 row sums to one
      for (std::uint32_t e = x.listed_begin[k]; e < x.listed_begin[k + 1]; ++e) {
        const double v = x.listed_value[std::size_t{e} * T + i];
        if (!std::isfinite(v) || v < 0.0) return fail(detail, "a listed mass is negative or not finite");
        sum += v;
      }
      if (std::fabs(sum - 1.0) > 1e-9) {
        return fail(detail, "P(S | " + context_name(m, S + k) + ", T=" + m.task_names[i] + ") sums to " +
                                std::to_string(sum), Status::kNotNormalised);
      }
    }
  }
  return Status::kOk;
}

}  // namespace taskrec::dbn

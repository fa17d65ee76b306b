#include <map>
#include <utility>

#include "algo/capacity.hpp"
#include "algo/dbn/learn.hpp"

namespace taskrec::dbn {

Status learn_contexts(std::span<const TrainingSequence> sequences, const LearnOptions& o, TaskModel& m,
                      std::string* detail) {
  auto fail = [&](Status st, const std::string& what) {
    if (detail) *detail = what;
    return st;
  };
  if (!(o.context_scale > 0.0)) return fail(Status::kInvalidArgument, "context_scale must be > 0");
  const std::size_t T = m.tasks(), S = m.subtasks();
  const long unknown = m.unknown;
  // (a, b) -> s2 -> count per task; std::map keeps the pairs sorted by (a, b) as SubtaskContexts wants.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::map<std::uint32_t, std::vector<double>>> counts;
  for (const TrainingSequence& seq : sequences) {
    if (seq.task >= T) return fail(Status::kInvalidArgument, "a training sequence names a task out of range");
    // t = 1: the pair (start, first subtask).
    for (std::size_t t = 1; t < seq.subtasks.size(); ++t) {
      const std::uint32_t a = t >= 2 ? seq.subtasks[t - 2] : static_cast<std::uint32_t>(S);
      const std::uint32_t b = seq.subtasks[t - 1], s2 = seq.subtasks[t];
      if (a > S || b >= S || s2 >= S) return fail(Status::kInvalidArgument, "a training sequence names a subtask out of range");
      auto& row = counts[{a, b}][s2];
      if (row.empty()) row.assign(T, 0.0);
      row[seq.task] += 1.0;
      if (unknown >= 0) row[static_cast<std::size_t>(unknown)] += 1.0;  // the background task counts every task's
    }
  }
  if (counts.size() > capacity::kMaxPairContexts) {
    return fail(Status::kCapacityExceeded, std::to_string(counts.size()) + " pair contexts > kMaxPairContexts " +
                                               std::to_string(capacity::kMaxPairContexts));
  }
  SubtaskContexts x;
  x.listed_begin.push_back(0);
  std::vector<double> n(T), d(T), lambda(T);
  for (const auto& [pair, successors] : counts) {
    x.first.push_back(pair.first);
    x.second.push_back(pair.second);
    std::fill(n.begin(), n.end(), 0.0);
    std::fill(d.begin(), d.end(), 0.0);
    for (const auto& [s2, c] : successors)
      for (std::size_t i = 0; i < T; ++i) {
        n[i] += c[i];
        d[i] += c[i] > 0 ? 1.0 : 0.0;
      }
    for (std::size_t i = 0; i < T; ++i) {
      lambda[i] = witten_bell_lambda(n[i], d[i], o.context_scale);
      x.keep.push_back(1.0 - lambda[i]);
    }
    for (const auto& [s2, c] : successors) {
      x.listed_to.push_back(s2);
      for (std::size_t i = 0; i < T; ++i) x.listed_value.push_back(n[i] > 0 ? lambda[i] * c[i] / n[i] : 0.0);
    }
    x.listed_begin.push_back(static_cast<std::uint32_t>(x.listed_to.size()));
  }
  if (x.listed_to.size() > capacity::kMaxContextEntries) {
    return fail(Status::kCapacityExceeded, std::to_string(x.listed_to.size()) +
                                               " listed order-2 successors > kMaxContextEntries");
  }
  m.contexts = std::move(x);
  return validate_contexts(m, detail);
}

}  // namespace taskrec::dbn

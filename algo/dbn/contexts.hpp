#pragma once
// Second-order context of the subtask chain: the two previous subtasks, where training showed them.
//
// The chain's hidden variable becomes a context c: either a single subtask (., b), context index b < |S|,
// or a pair (a, b) that training showed as a trigram context in some task, context index |S| + k. Every
// context has a current subtask sub(c) = b, which is what the evidence sees and what the subtask marginals
// report (summed over the contexts with the same sub). After the subtask s2 the next context is
// next(c, s2) = (b, s2) when that pair is a context, else (., s2): deterministic. The start of a sequence
// is a subtask of its own in the pairs, a = |S| (`start`), so that the step after the first one has a
// context too: the chain starts, and a restart lands, in (start, s) when that pair is a context, else in
// (., s).
//
// For a pair context k = (a, b) and task i, the subtask transition interpolates the pair's counts with the
// order-1 CPT of the model (TaskModel::subtask_transition):
//   P(s2 | (a, b), i) = lambda2(k, i) n(i, a, b, s2) / n(i, a, b) + (1 - lambda2(k, i)) P(s2 | b, i)
// stored as keep[k * |T| + i] = 1 - lambda2 and the listed order-2 masses lambda2 n(i, a, b, s2) / n(i, a, b)
// per successor. A task that never showed (a, b) has keep 1 and no mass: order 1 exactly, and so is every
// context (., b). A model without pair contexts is the order-1 model.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/status.hpp"

namespace taskrec::dbn {

struct TaskModel;

struct SubtaskContexts {
  // Pair context k is (first[k], second[k]), first[k] = |S| for the start; sorted by (first, second), no
  // pair twice.
  std::vector<std::uint32_t> first, second;
  std::vector<double> keep;                 // [k * |T| + i] = 1 - lambda2(k, i), in [0, 1]
  std::vector<std::uint32_t> listed_begin;  // CSR over k of the listed order-2 successors, size pairs + 1
  std::vector<std::uint32_t> listed_to;     // successor s2 of entry e
  std::vector<double> listed_value;         // [e * |T| + i] = lambda2 n(i, a, b, s2) / n(i, a, b)

  std::size_t pairs() const { return first.size(); }
  bool empty() const { return first.empty(); }
};

// Contexts |S| + pairs.
std::size_t context_count(const TaskModel& m);
// sub(c): the current subtask of context c.
std::size_t context_sub(const TaskModel& m, std::size_t c);
// The pair context (a, b) as a context index, or -1. O(log pairs).
long find_pair_context(const TaskModel& m, std::size_t a, std::size_t b);
// next(c, s2): (sub(c), s2) when that pair is a context, else (., s2) = s2.
std::size_t next_context(const TaskModel& m, std::size_t c, std::size_t s2);
// The context the chain starts in (and a restart lands in) with the subtask s: (start, s) or (., s).
std::size_t initial_context(const TaskModel& m, std::size_t s);
// Reference accessor P(S_t = s2 | context c, T_{t-1} = i), O(nnz of a row); for tests and tools.
double context_transition(const TaskModel& m, std::size_t i, std::size_t c, std::size_t s2);
// "take cup" or "put bowl > take cup" (a pair context, oldest first).
std::string context_name(const TaskModel& m, std::size_t c);

// Sizes against the model and algo/capacity.hpp, pairs sorted and in range, keep in [0, 1], every
// row (pair context, task) summing to one within 1e-9. Called by TaskModel::validate().
Status validate_contexts(const TaskModel& m, std::string* detail);

}  // namespace taskrec::dbn

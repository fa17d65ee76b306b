#pragma once
// The task DBN's parameters: every conditional probability table of the paper's network (Fig. 3).
//
// Per slice t the network has the task T_t, the subtask S_t (an (action, object) pair or `nothing`), the
// observed object O_t and the observed action A_t. Edges: T_1 -> S_1 in the first slice;
// T_{t-1} -> T_t, S_{t-1} -> S_t, T_{t-1} -> S_t between slices; S_t -> T_t, S_t -> O_t, S_t -> A_t inside
// a slice. Hence
//   P(T_1, S_1)                 = P(T_1) P(S_1 | T_1)
//   P(T_t, S_t | T_{t-1}, S_{t-1}) = P(S_t | S_{t-1}, T_{t-1}) P(T_t | T_{t-1}, S_t)
//   P(O_t | S_t) = C_O[object(S_t)][O_t],  P(A_t | S_t) = C_A[action(S_t)][A_t].
//
// Storage. Both transition tables are kept either dense or sparse (the `Storage` of the model). Sparse
// means "background plus listed entries": every row has one background value spread over all its columns
// (the smoothing mass) plus a short list of columns with extra mass (what training saw). Real task models
// have few successors per subtask, so a filter step costs O(|T|·(|S| + nnz)) instead of O(|T|·|S|²).
// The listed subtask transitions are stored by destination (for each s2 the subtasks s that lead to it):
// the step then gathers into one output row at a time, which stays in L1, instead of scattering into
// rows all over the joint.
//
// Tables are allocated once, when the model is built; nothing here allocates afterwards.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/aligned.hpp"
#include "algo/dbn/contexts.hpp"
#include "algo/status.hpp"

namespace taskrec::dbn {

enum class Storage : std::uint8_t { kDense, kSparse };
constexpr const char* to_string(Storage s) { return s == Storage::kDense ? "dense" : "sparse"; }

// The precision of the filter step's state (the prediction, the weights, the propagated rows) and of the
// tables it streams. Double: every table and state entry a double (the listed subtask masses are single
// precision either way). Single (sparse storage only): the prediction and the tables of `SingleTables`
// in float, which halves the bytes a step moves; the sums that decide the results (the evidence
// probability, the log-likelihood, the normalisation, the task and subtask marginals, the background
// term) are still accumulated in double, and each step is normalised, so the error does not grow with
// the slices (tests/test_filter.cpp holds it to the double path within 1e-5). set_precision() picks it.
enum class Precision : std::uint8_t { kDouble, kSingle };
constexpr const char* to_string(Precision p) { return p == Precision::kDouble ? "double" : "single"; }

// The sparse tables a single-precision step streams, in float, with 8-bit task indices (kMaxTasks <= 256):
// per task switch 6 bytes instead of 12. Derived from the model's double tables by set_precision().
struct SingleTables {
  AlignedVector<float> subtask_background;       // [s * |T| + i], as TaskModel::subtask_background
  AlignedVector<float> task_background;          // [s2 * |T| + i]
  AlignedVector<float> task_stay;                // [s2 * |T| + i]
  AlignedVector<float> subtask_backoff;          // [s2 * |T| + i], as TaskModel::subtask_backoff (or empty)
  std::vector<std::uint8_t> task_entry_from;     // i of switch k
  std::vector<std::uint8_t> task_entry_to;       // j of switch k
  std::vector<float> task_entry_value;           // extra mass of switch k
};

// How an observed label (object or action) depends on the true label of the subtask.
// Default: P(observed = true) = 1 - confusion, the rest spread evenly over the other labels. A matrix
// learned from labelled classifier outputs replaces it when present.
struct LabelChannel {
  std::size_t labels = 0;
  double confusion = 0.0;
  std::vector<double> matrix;  // optional, labels x labels, row = true label, column = observed label

  double probability(std::size_t true_label, std::size_t observed) const;
  // out[l] = sum_o P(observed = o | true = l) evidence[o] for every true label l. O(labels) for the
  // default channel, O(labels^2) with a learned matrix. Does not allocate.
  void likelihood(const double* evidence, double* out) const;
};

struct TaskModel {
  // Vocabularies. Index 0 of both label vocabularies is `none` (no object, no action); the subtask
  // `nothing` is the pair (none, none), the final state of every training sequence.
  std::vector<std::string> task_names;
  std::vector<std::string> action_names;
  std::vector<std::string> object_names;
  std::vector<std::uint16_t> subtask_action;  // per subtask, an index into action_names
  std::vector<std::uint16_t> subtask_object;  // per subtask, an index into object_names
  std::size_t nothing = 0;                    // index of the subtask `nothing`

  std::vector<double> task_prior;    // P(T_1 = i): [i]
  std::vector<double> subtask_init;  // P(S_1 = s | T_1 = i): [s * |T| + i]

  Storage storage = Storage::kSparse;
  // Subtask transitions P(S_t = s2 | S_{t-1} = s, T_{t-1} = i).
  std::vector<double> subtask_dense;        // dense: [(s2 * |S| + s) * |T| + i], by destination as below
  std::vector<double> subtask_background;   // sparse: [s * |T| + i], added to every column s2
  // sparse, optional: the back-off shape [s2 * |T| + i] = |S| · u(s2 | i), where u is the per-task back-off
  // distribution of the subtask transition (it sums to |S| over s2 for every task). Column s2 of row
  // (s, i) then gets subtask_background[s * |T| + i] · shape instead of the background alone: the rank-one
  // part P(S | T) of an interpolated (back-off) CPT, one vector per task, so a step stays
  // O(|T|·(|S| + nnz)). Empty: uniform, shape 1.
  std::vector<double> subtask_backoff;
  std::vector<std::uint32_t> listed_begin;  // sparse: CSR rows over the destination s2, size |S| + 1
  std::vector<std::uint32_t> listed_from;   // sparse: the predecessor s of listed entry k
  // sparse: [k * |T| + i], extra mass of entry k for task i. Single precision: this is the largest table
  // (|T| values per listed transition) and a filter step streams all of it, so halving it halves the
  // step's memory traffic; the backgrounds are then settled in double so that every row still sums to 1.
  AlignedVector<float> listed_value;  // 64-byte aligned: the step loads 16 of them at a time
  // Task transitions P(T_t = j | T_{t-1} = i, S_t = s2).
  std::vector<double> task_dense;               // dense: [(s2 * |T| + i) * |T| + j]
  std::vector<double> task_background;          // sparse: [s2 * |T| + i], added to every j
  std::vector<double> task_stay;                // sparse: [s2 * |T| + i], extra mass of j = i (no switch)
  std::vector<std::uint32_t> task_entry_begin;  // sparse: CSR rows over s2 of listed switches, size |S| + 1
  std::vector<std::uint16_t> task_entry_from;   // sparse: i of switch k
  std::vector<std::uint16_t> task_entry_to;     // sparse: j of switch k (never i: staying is task_stay)
  std::vector<double> task_entry_value;         // sparse: extra mass of switch k

  // Task switching with a restart: with probability `restart` per slice the person leaves task i for
  // another task j, chosen with P(j | i) = task_prior[j] / (1 - task_prior[i]), and the subtask chain
  // restarts in j from P(S_1 | T_1 = j):
  //   P(s2, j | s, i) = (1 - restart) P(s2 | s, i) P(j | i, s2) + restart P(j | i) P(S_1 = s2 | j).
  // Rank one per task again (it needs only the task marginal), so the step keeps its cost. [0, 1).
  double restart = 0.0;
  // The background task (`unknown`, "none of the known tasks") or -1; it is one more task of the tables.
  long unknown = -1;
  // Second-order context of the subtask chain (contexts.hpp); empty: the chain is first order. Only the
  // exact ContextFilter (context_filter.hpp) reads it; TaskFilter steps the order-1 tables above.
  SubtaskContexts contexts;

  // The filter step's precision; kSingle needs sparse storage and `single` built from the tables above
  // (set_precision(); convert_storage() keeps them in step).
  Precision precision = Precision::kDouble;
  SingleTables single;

  LabelChannel object_channel;
  LabelChannel action_channel;

  std::size_t tasks() const { return task_names.size(); }
  std::size_t subtasks() const { return subtask_action.size(); }
  std::size_t objects() const { return object_names.size(); }
  std::size_t actions() const { return action_names.size(); }

  // Reference accessors, O(nnz of a row); for tests, tools and brute-force checks, not for the filter.
  double subtask_transition(std::size_t i, std::size_t s, std::size_t s2) const;
  double task_transition(std::size_t i, std::size_t s2, std::size_t j) const;
  double initial(std::size_t i, std::size_t s) const { return task_prior[i] * subtask_init[s * tasks() + i]; }
  // P(T_t = j | T_{t-1} = i) of a restart (0 for j = i).
  double restart_target(std::size_t i, std::size_t j) const;
  // P(S_t = s2, T_t = j | S_{t-1} = s, T_{t-1} = i), the restart included.
  double joint_transition(std::size_t i, std::size_t s, std::size_t j, std::size_t s2) const;

  // "take cup", or "nothing".
  std::string subtask_name(std::size_t s) const;
  // The subtask of this (action, object) pair, or -1.
  long find_subtask(std::size_t action, std::size_t object) const;

  // Sizes against algo/capacity.hpp, table sizes against the vocabularies, every distribution
  // non-negative and summing to one within 1e-9. `detail` receives what is wrong.
  Status validate(std::string* detail = nullptr) const;
};

// One listed subtask transition s -> s2 with its extra mass for every task (|T| values).
struct ListedTransition {
  std::uint32_t from = 0;
  std::uint32_t to = 0;
  std::vector<double> mass;
};

// Stores `listed` as the model's sparse subtask transitions (ordered by destination, then source) and
// sets every background to (1 - listed mass of its row) / |S|, so that each row sums to one exactly with
// the stored single-precision values. Sets storage to sparse; the task transitions are left as they are.
void set_listed_transitions(TaskModel& model, std::vector<ListedTransition> listed);

// Converts the transition tables of a valid model to the other storage (dense <-> sparse), exactly.
// Refuses (kCapacityExceeded) a dense table larger than capacity::kMaxDenseEntries.
Status convert_storage(TaskModel& model, Storage to);

// The storage a model should use: sparse unless its rows are dense enough that dense is cheaper.
Storage preferred_storage(const TaskModel& model);

// Sets the filter step's precision; kSingle builds `model.single` from the sparse tables (call it after
// the last change to them). Refuses (kInvalidArgument) kSingle with dense storage.
Status set_precision(TaskModel& model, Precision precision);

// The precision a model should use: single for sparse models of at least
// capacity::kSinglePrecisionStates states |T|·|S|, double otherwise.
Precision preferred_precision(const TaskModel& model);

}  // namespace taskrec::dbn

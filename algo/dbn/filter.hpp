#pragma once
// Filtering of the task DBN: the belief over (T_t, S_t) given the evidence of slices 1..t.
//
// Two engines share one interface:
//   kExact         the joint over (T, S), exact; the default.
//   kBoyenKoller   the paper's choice: T and S as separate clusters, the belief kept as the product of
//                  their marginals, propagated exactly one slice and projected back (Boyen & Koller 1998).
// Filtering starts at the first slice (from P(T_1) P(S_1 | T_1)); the paper could only start at t = 2.
//
// Each update also computes the prediction for the next slice, p(T_{t+1}, S_{t+1} | e_1..t) (the
// paper's eq. 1, x_{t+1} = A x_t), which the next update multiplies by its evidence: one propagation per
// slice. The constructor allocates every buffer; update() allocates nothing and throws nothing. A model
// in single precision (TaskModel::precision, set_precision()) has its step run in float, its marginals,
// log-likelihood and normalisation still in double (docs/dbn.md).
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "algo/dbn/evidence.hpp"
#include "algo/dbn/joint_table.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

enum class Engine : unsigned char { kExact, kBoyenKoller };
class ContextFilter;
constexpr const char* to_string(Engine e) { return e == Engine::kExact ? "exact" : "bk"; }

struct FilterOptions {
  // Evidence whose probability under the prediction is below this is `inconsistent`: the update then
  // uses the likelihood plus this floor, so the belief stays defined (no NaN) and the slice is flagged.
  double evidence_floor = 1e-12;
  // Step a small double-precision model (dbn::uses_joint_table()) with its joint transition matrix
  // (joint_table.hpp). false: always the factored step of the model's storage (for comparisons).
  bool joint_table = true;
};

struct UpdateResult {
  Status status = Status::kOk;       // kInvalidArgument: evidence rejected, belief unchanged
  bool inconsistent = false;         // the evidence floor was applied
  double evidence_probability = 0;   // p(e_t | e_1..t-1), before any floor
};

// The evidence step both filters share: L(s) = (C_O v_O)[object(s)] (C_A v_A)[action(s)] for every subtask
// of the model (the evidence vectors normalised) and z = sum_s L(s) predicted_subtask[s]; below the floor
// the likelihood gets the floor added (`inconsistent`) and z is summed again. kInvalidArgument: evidence
// that does not fit the model. Buffers: |O|, |A| and |S| values. Does not allocate.
UpdateResult slice_likelihood(const TaskModel& model, const Evidence& e, double evidence_floor,
                              const double* predicted_subtask, double* object_likelihood, double* action_likelihood,
                              double* likelihood, double& z);

// A model with pair contexts (TaskModel::contexts, second order) is stepped by a ContextFilter inside
// (context_filter.hpp) with the exact engine: the marginals and belief() are then its, summed over the
// contexts of each subtask. Boyen-Koller runs the order-1 tables of such a model.
class TaskFilter {
 public:
  TaskFilter(const TaskModel& model, Engine engine, FilterOptions options = {});
  TaskFilter(TaskFilter&&) noexcept;
  ~TaskFilter();

  // Back to before the first slice: the prediction is P(T_1) P(S_1 | T_1).
  void reset();
  UpdateResult update(const Evidence& evidence);

  const TaskModel& model() const { return model_; }
  Engine engine() const { return engine_; }
  // Whether the step runs on the model's pair contexts (second order).
  bool uses_contexts() const { return context_ != nullptr; }
  // Whether the step runs on the model's joint transition matrix (joint_table.hpp).
  bool uses_joint_table() const { return table_.states != 0; }
  std::size_t slices() const { return slices_; }
  double log_likelihood() const { return log_likelihood_; }
  std::size_t inconsistent_count() const { return inconsistent_count_; }

  // After slice t: the belief p(T_t, S_t | e_1..t) ([s * |T| + i]; for BK the product of the marginals)
  // and its marginals. Before the first slice they hold the prediction for slice 1.
  // Formed on the first call after an update (a pass over |T|·|S| values, no allocation), since the
  // filter step itself does not need it.
  std::span<const double> belief() const;
  std::span<const double> task_belief() const { return task_; }
  std::span<const double> subtask_belief() const { return subtask_; }
  // The marginals of the prediction for slice t+1: p(S_{t+1} | e_1..t) is the one-step prediction.
  std::span<const double> predicted_tasks() const { return predicted_task_; }
  std::span<const double> predicted_subtasks() const { return predicted_subtask_; }

 private:
  void normalise_prediction();
  void propagate_joint_table(bool exact);
  void copy_context_marginals();

  const TaskModel& model_;
  Engine engine_;
  FilterOptions options_;
  std::size_t slices_ = 0;
  double log_likelihood_ = 0.0;
  std::size_t inconsistent_count_ = 0;
  // joint_ is the belief; after an update it is pending, formed by belief() when asked: prior (next_)
  // times weight_ (exact), subtask_ times task_ (Boyen-Koller).
  mutable std::vector<double> joint_;
  mutable bool joint_pending_ = false;
  std::vector<double> task_, subtask_;
  // predicted_ is kept as propagated (its mass is 1 up to rounding, `predicted_mass_`); the update divides
  // by it, which saves a pass over the joint. Its marginals are normalised.
  std::vector<double> predicted_, predicted_task_, predicted_subtask_;
  // the propagation's output, swapped with predicted_; then the slice's prior. With a joint table both
  // hold its `stride` values (the padding 0).
  std::vector<double> next_;
  double predicted_mass_ = 1.0;
  std::vector<double> likelihood_, object_likelihood_, action_likelihood_;
  std::vector<double> weight_;      // per subtask: likelihood / p(e_t) / predicted mass
  JointTable table_;                // small models: the joint transition matrix (else empty)
  std::vector<double> background_;  // per task: the background term of the belief (sparse storage)
  // Single precision (model.precision): the prediction and the propagation's output in float instead of
  // predicted_ and next_ (which are then empty), with the weights and, for Boyen-Koller, the marginals
  // the propagation reads, in float too.
  bool single_ = false;
  AlignedVector<float> predicted_f_, next_f_;
  std::vector<float> weight_f_, task_f_, subtask_f_;
  std::unique_ptr<ContextFilter> context_;  // second order: the step (else null)
};

}  // namespace taskrec::dbn

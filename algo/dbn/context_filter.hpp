#pragma once
// Exact filtering of the task DBN with a second-order subtask chain: the belief over (T_t, C_t), C_t the
// context of contexts.hpp (the current subtask, with the one before it where training showed that pair).
//
// One slice, for the belief b(c, i) = p̂(c, i) L(sub(c)) / p(e_t):
//   q(b, i)    = sum over the contexts c with sub(c) = b of b(c, i) keep(c, i)     (the order-1 share)
//   m(c2, i)   = sum_b q(b, i) P(s2 | b, i) routed to next(b, s2)                  (order 1, rank-one back-off)
//              + sum over pair contexts c of b(c, i) lambda2 n(i, c, s2) / n(i, c) routed to next(c, s2)
//   p̂'(c2, j) = (1 - restart) sum_i m(c2, i) P(j | i, sub(c2)) + [c2 = (., s2)] restart P(j | i) P(S_1 = s2 | j)
// The order-1 flow into s2 is summed first as today's step does (the background once per task, times the
// back-off shape, plus the listed transitions); then, for every pair context (b, s2), the flow from b
// (q(b, i) P(s2 | b, i)) is moved from (., s2) to (b, s2). A slice costs
// O(|T|·(|C| + |S| + nnz + pairs + order-2 entries)) and allocates nothing; the constructor sizes every
// buffer to the model. The subtask marginals, the prediction's included, are summed over the contexts of
// each subtask, so a caller sees the same interface as TaskFilter. Double precision, either storage of the
// order-1 tables; Boyen-Koller is not offered here (TaskFilter runs it on the order-1 tables).
#include <cstddef>
#include <span>
#include <vector>

#include "algo/dbn/evidence.hpp"
#include "algo/dbn/filter.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

class ContextFilter {
 public:
  explicit ContextFilter(const TaskModel& model, FilterOptions options = {});

  void reset();
  UpdateResult update(const Evidence& evidence);

  const TaskModel& model() const { return model_; }
  std::size_t slices() const { return slices_; }
  double log_likelihood() const { return log_likelihood_; }
  std::size_t inconsistent_count() const { return inconsistent_count_; }

  std::span<const double> task_belief() const { return task_; }
  std::span<const double> subtask_belief() const { return subtask_; }
  std::span<const double> predicted_tasks() const { return predicted_task_; }
  std::span<const double> predicted_subtasks() const { return predicted_subtask_; }
  // p(C_{t+1}, T_{t+1} | e_1..t), [c * |T| + i], normalised.
  std::span<const double> predicted_joint() const { return predicted_; }
  // The belief p(S_t, T_t | e_1..t) summed over the contexts of each subtask into joint[s * |T| + i]
  // (|S|·|T| values; before the first slice the prediction for slice 1). O(|C|·|T|), no allocation.
  void subtask_joint(double* joint) const;

 private:
  void propagate();
  void finish_prediction();   // the prediction's marginals summed, then normalise_prediction()
  void normalise_prediction();  // the prediction and its marginals divided by its mass

  const TaskModel& model_;
  FilterOptions options_;
  std::size_t T_ = 0, S_ = 0, C_ = 0;
  std::size_t slices_ = 0;
  double log_likelihood_ = 0.0;
  std::size_t inconsistent_count_ = 0;
  std::vector<std::uint32_t> sub_;          // sub(c)
  std::vector<std::uint32_t> start_;        // the initial context of each subtask
  std::vector<std::uint32_t> route_listed_;  // order-2 entry e -> next(pair context of e, listed_to[e])
  std::vector<double> pair_order1_;          // [k * |T| + i]: P(s2 | b, i) of pair context k = (b, s2)
  std::vector<double> predicted_, next_, weight_, q_, likelihood_, object_likelihood_, action_likelihood_;
  std::vector<double> task_, subtask_, predicted_task_, predicted_subtask_, restart_weight_;
};

}  // namespace taskrec::dbn

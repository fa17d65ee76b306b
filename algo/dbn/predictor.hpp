#pragma once
// Prediction beyond one slice, from a belief over (T_t, S_t):
//  - n-step marginals p(S_{t+n} | e_1..t) and p(T_{t+n} | e_1..t) for n = 1..N (the paper calls n-step
//    prediction open; in a DBN without future evidence it is n propagations of the belief);
//  - the most probable remaining sequence up to `nothing`: the best path over (T, S) by max-product
//    (Viterbi in the joint space) over at most N slices, its subtasks read off the path;
//  - the expected number of subtasks still to come before `nothing`, sum over k of P(first `nothing` at
//    t+k)·(k-1), summed over a horizon with the mass that has not ended by then reported as the tail.
// The constructor allocates every buffer for horizon N; the calls allocate nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

struct RemainingSequence {
  std::size_t length = 0;  // subtasks before `nothing`; 0 when the best path ends at once
  std::array<std::uint32_t, capacity::kMaxPredictionSteps> subtask{};
  std::array<std::uint16_t, capacity::kMaxPredictionSteps> task{};
  double probability = 0.0;  // of the whole joint path, `nothing` included
  bool reached_nothing = false;  // false: no path reached `nothing` within the horizon
};

struct Completion {
  double expected_steps = 0.0;  // expected subtasks before `nothing`, over the horizon
  double tail = 0.0;            // probability of not having reached `nothing` within the horizon
  std::size_t horizon = 0;
};

class Predictor {
 public:
  // horizon: the N of n-step marginals and of the remaining sequence, 1..capacity::kMaxPredictionSteps.
  Predictor(const TaskModel& model, std::size_t horizon);

  std::size_t horizon() const { return horizon_; }

  // n-step marginals for n = 1..steps (steps <= horizon), from `belief` ([s * |T| + i]).
  // subtasks[(n-1) * |S| + s], tasks[(n-1) * |T| + i]; spans sized by the caller.
  Status marginals(std::span<const double> belief, std::size_t steps, std::span<double> subtasks,
                   std::span<double> tasks);
  Status remaining(std::span<const double> belief, RemainingSequence& out);
  Completion completion(std::span<const double> belief, std::size_t horizon = capacity::kMaxCompletionHorizon);

 private:
  const TaskModel& model_;
  std::size_t horizon_;
  std::vector<double> a_, b_;
  std::vector<unsigned> back_;  // horizon x |S| x |T| predecessor joint indices
};

}  // namespace taskrec::dbn

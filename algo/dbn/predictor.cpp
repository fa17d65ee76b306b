#include "algo/dbn/predictor.hpp"

#include <algorithm>

#include "algo/dbn/transition.hpp"

namespace taskrec::dbn {

Predictor::Predictor(const TaskModel& model, std::size_t horizon)
    : model_(model), horizon_(std::clamp<std::size_t>(horizon, 1, capacity::kMaxPredictionSteps)) {
  const std::size_t n = model.tasks() * model.subtasks();
  a_.assign(n, 0.0);
  b_.assign(n, 0.0);
  back_.assign(n * horizon_, 0);
}

Status Predictor::marginals(std::span<const double> belief, std::size_t steps, std::span<double> subtasks,
                            std::span<double> tasks) {
  const std::size_t T = model_.tasks(), S = model_.subtasks();
  if (belief.size() != S * T || steps > horizon_ || subtasks.size() < steps * S || tasks.size() < steps * T) {
    return Status::kInvalidArgument;
  }
  std::copy(belief.begin(), belief.end(), a_.begin());
  for (std::size_t n = 0; n < steps; ++n) {
    propagate(model_, a_.data(), b_.data(), tasks.data() + n * T, subtasks.data() + n * S);
    std::swap(a_, b_);
  }
  return Status::kOk;
}

Status Predictor::remaining(std::span<const double> belief, RemainingSequence& out) {
  const std::size_t T = model_.tasks(), S = model_.subtasks(), nothing = model_.nothing;
  if (belief.size() != S * T) return Status::kInvalidArgument;
  out = RemainingSequence{};
  // Candidate k = 0: the belief is already at `nothing`.
  double best = -1.0;
  std::size_t best_k = 0, best_state = 0;
  for (std::size_t i = 0; i < T; ++i) {
    if (belief[nothing * T + i] > best) {
      best = belief[nothing * T + i];
      best_state = nothing * T + i;
    }
  }
  std::copy(belief.begin(), belief.end(), a_.begin());
  for (std::size_t i = 0; i < T; ++i) a_[nothing * T + i] = 0.0;  // paths end at their first `nothing`
  for (std::size_t k = 1; k <= horizon_; ++k) {
    unsigned* back = &back_[(k - 1) * S * T];
    propagate_max(model_, a_.data(), b_.data(), back);
    for (std::size_t i = 0; i < T; ++i) {
      if (b_[nothing * T + i] > best) {
        best = b_[nothing * T + i];
        best_k = k;
        best_state = nothing * T + i;
      }
      b_[nothing * T + i] = 0.0;
    }
    std::swap(a_, b_);
  }
  out.probability = best;
  out.reached_nothing = best > 0.0;
  // Walk back from the terminal `nothing` at slice best_k; the subtasks before it are the sequence.
  out.length = best_k == 0 ? 0 : best_k - 1;
  std::size_t state = best_state;
  for (std::size_t k = best_k; k >= 1; --k) {
    const std::size_t prev = back_[(k - 1) * S * T + state];
    if (k >= 2) {
      out.subtask[k - 2] = static_cast<std::uint32_t>(prev / T);
      out.task[k - 2] = static_cast<std::uint16_t>(prev % T);
    }
    state = prev;
  }
  return Status::kOk;
}

Completion Predictor::completion(std::span<const double> belief, std::size_t horizon) {
  const std::size_t T = model_.tasks(), S = model_.subtasks(), nothing = model_.nothing;
  Completion c;
  c.horizon = std::min(horizon, capacity::kMaxCompletionHorizon);
  if (belief.size() != S * T) return c;
  std::copy(belief.begin(), belief.end(), a_.begin());
  double alive = 0.0;
  for (std::size_t i = 0; i < T; ++i) a_[nothing * T + i] = 0.0;  // already done: 0 steps remain
  for (double p : a_) alive += p;
  for (std::size_t k = 1; k <= c.horizon && alive > 0.0; ++k) {
    propagate(model_, a_.data(), b_.data());
    double ended = 0.0;
    for (std::size_t i = 0; i < T; ++i) {
      ended += b_[nothing * T + i];
      b_[nothing * T + i] = 0.0;
    }
    c.expected_steps += ended * static_cast<double>(k - 1);
    alive = 0.0;
    for (double p : b_) alive += p;
    std::swap(a_, b_);
  }
  c.tail = alive;
  return c;
}

}  // namespace taskrec::dbn

#include "algo/dbn/context_filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "algo/capacity.hpp"

namespace taskrec::dbn {

ContextFilter::ContextFilter(const TaskModel& model, FilterOptions options) : model_(model), options_(options) {
  T_ = model.tasks();
  S_ = model.subtasks();
  C_ = context_count(model);
  const SubtaskContexts& x = model.contexts;
  sub_.resize(C_);
  for (std::size_t c = 0; c < C_; ++c) sub_[c] = static_cast<std::uint32_t>(context_sub(model, c));
  route_listed_.resize(x.listed_to.size());
  for (std::size_t k = 0; k < x.pairs(); ++k)
    for (std::uint32_t e = x.listed_begin[k]; e < x.listed_begin[k + 1]; ++e)
      route_listed_[e] = static_cast<std::uint32_t>(next_context(model, S_ + k, x.listed_to[e]));
  start_.resize(S_);
  for (std::size_t s = 0; s < S_; ++s) start_[s] = static_cast<std::uint32_t>(initial_context(model, s));
  // P(s2 | b, i) of the order-1 table for every pair context (b, s2): the flow the step moves to it.
  pair_order1_.assign(x.pairs() * T_, 0.0);
  for (std::size_t k = 0; k < x.pairs(); ++k) {
    if (x.first[k] == S_) continue;  // (start, s2): where the chain starts, no flow leads to it
    for (std::size_t i = 0; i < T_; ++i) pair_order1_[k * T_ + i] = model.subtask_transition(i, x.first[k], x.second[k]);
  }
  predicted_.assign(C_ * T_, 0.0);
  next_.assign(C_ * T_, 0.0);
  q_.assign(S_ * T_, 0.0);
  weight_.assign(S_, 0.0);
  likelihood_.assign(S_, 0.0);
  object_likelihood_.assign(model.objects(), 0.0);
  action_likelihood_.assign(model.actions(), 0.0);
  task_.assign(T_, 0.0);
  subtask_.assign(S_, 0.0);
  predicted_task_.assign(T_, 0.0);
  predicted_subtask_.assign(S_, 0.0);
  restart_weight_.assign(T_, 0.0);
  reset();
}

void ContextFilter::reset() {
  std::fill(predicted_.begin(), predicted_.end(), 0.0);
  for (std::size_t s = 0; s < S_; ++s)
    for (std::size_t i = 0; i < T_; ++i) predicted_[start_[s] * T_ + i] = model_.initial(i, s);
  finish_prediction();
  std::copy(predicted_task_.begin(), predicted_task_.end(), task_.begin());
  std::copy(predicted_subtask_.begin(), predicted_subtask_.end(), subtask_.begin());
  slices_ = 0;
  log_likelihood_ = 0.0;
  inconsistent_count_ = 0;
}

UpdateResult ContextFilter::update(const Evidence& e) {
  double z = 0.0;
  const UpdateResult result = slice_likelihood(model_, e, options_.evidence_floor, predicted_subtask_.data(),
                                               object_likelihood_.data(), action_likelihood_.data(),
                                               likelihood_.data(), z);
  if (result.status != Status::kOk) return result;
  if (result.inconsistent) ++inconsistent_count_;
  for (std::size_t s = 0; s < S_; ++s) {
    weight_[s] = likelihood_[s] / z;
    subtask_[s] = likelihood_[s] * predicted_subtask_[s] / z;
  }
  propagate();
  log_likelihood_ += std::log(z);
  ++slices_;
  return result;
}

void ContextFilter::propagate() {
  const TaskModel& m = model_;
  const SubtaskContexts& x = m.contexts;
  const std::size_t T = T_, S = S_;
  std::fill(next_.begin(), next_.end(), 0.0);
  std::fill(q_.begin(), q_.end(), 0.0);
  std::fill(task_.begin(), task_.end(), 0.0);
  // The belief, context by context: its task marginal, the order-1 share q per current subtask, and the
  // pair contexts' own (order-2) mass scattered to the contexts it leads to.
  for (std::size_t c = 0; c < C_; ++c) {
    const std::size_t b = sub_[c];
    const double w = weight_[b];
    const double* p = &predicted_[c * T];
    double* q = &q_[b * T];
    if (c < S) {
      for (std::size_t i = 0; i < T; ++i) {
        const double v = p[i] * w;
        task_[i] += v;
        q[i] += v;
      }
      continue;
    }
    const std::size_t k = c - S;
    const double* keep = &x.keep[k * T];
    for (std::size_t i = 0; i < T; ++i) {
      const double v = p[i] * w;
      task_[i] += v;
      q[i] += v * keep[i];
    }
    for (std::uint32_t e = x.listed_begin[k]; e < x.listed_begin[k + 1]; ++e) {
      const double* value = &x.listed_value[std::size_t{e} * T];
      double* o = &next_[std::size_t{route_listed_[e]} * T];
      for (std::size_t i = 0; i < T; ++i) o[i] += p[i] * w * value[i];
    }
  }
  // The order-1 flow of q into every (., s2).
  if (m.storage == Storage::kSparse) {
    std::array<double, capacity::kMaxTasks> background{};
    for (std::size_t b = 0; b < S; ++b)
      for (std::size_t i = 0; i < T; ++i) background[i] += q_[b * T + i] * m.subtask_background[b * T + i];
    const bool shaped = !m.subtask_backoff.empty();
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      double* o = &next_[s2 * T];
      const double* shape = shaped ? &m.subtask_backoff[s2 * T] : nullptr;
      for (std::size_t i = 0; i < T; ++i) o[i] += background[i] * (shaped ? shape[i] : 1.0);
      for (std::uint32_t l = m.listed_begin[s2]; l < m.listed_begin[s2 + 1]; ++l) {
        const double* qb = &q_[std::size_t{m.listed_from[l]} * T];
        const float* value = &m.listed_value[std::size_t{l} * T];
        for (std::size_t i = 0; i < T; ++i) o[i] += qb[i] * static_cast<double>(value[i]);
      }
    }
  } else {
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      double* o = &next_[s2 * T];
      for (std::size_t b = 0; b < S; ++b) {
        const double* table = &m.subtask_dense[(s2 * S + b) * T];
        const double* qb = &q_[b * T];
        for (std::size_t i = 0; i < T; ++i) o[i] += qb[i] * table[i];
      }
    }
  }
  // The flow from b into s2 belongs to the pair context (b, s2) where there is one ((start, s2) is only
  // entered at the start and by a restart).
  for (std::size_t k = 0; k < x.pairs(); ++k) {
    const std::size_t b = x.first[k], s2 = x.second[k];
    if (b == S) break;  // the start pairs sort last
    const double* qb = &q_[b * T];
    const double* p = &pair_order1_[k * T];
    double* from = &next_[s2 * T];
    double* to = &next_[(S + k) * T];
    for (std::size_t i = 0; i < T; ++i) {
      const double v = qb[i] * p[i];
      from[i] -= v;
      to[i] += v;
    }
  }
  // The task transition of each destination row, and the restart into the initial context of s2.
  const bool restart = m.restart > 0.0 && T > 1;
  if (restart) {
    double total = 0.0;
    for (std::size_t i = 0; i < T; ++i) total += m.task_prior[i] < 1.0 ? task_[i] / (1.0 - m.task_prior[i]) : 0.0;
    for (std::size_t j = 0; j < T; ++j) {
      const double own = m.task_prior[j] < 1.0 ? task_[j] / (1.0 - m.task_prior[j]) : 0.0;
      restart_weight_[j] = m.restart * m.task_prior[j] * (total - own);
    }
  }
  const double stay = restart ? 1.0 - m.restart : 1.0;
  std::array<double, capacity::kMaxTasks> row;
  // The prediction's marginals are summed as its rows are written.
  std::fill(predicted_task_.begin(), predicted_task_.end(), 0.0);
  std::fill(predicted_subtask_.begin(), predicted_subtask_.end(), 0.0);
  for (std::size_t c2 = 0; c2 < C_; ++c2) {
    const std::size_t s2 = sub_[c2];
    double* o = &next_[c2 * T];
    // The moves above leave rounding below zero where a whole row was moved.
    for (std::size_t i = 0; i < T; ++i) row[i] = std::max(o[i], 0.0);
    if (m.storage == Storage::kDense) {
      std::fill(o, o + T, 0.0);
      const double* table = &m.task_dense[s2 * T * T];
      for (std::size_t i = 0; i < T; ++i)
        for (std::size_t j = 0; j < T; ++j) o[j] += row[i] * table[i * T + j];
    } else {
      double common = 0.0;
      for (std::size_t i = 0; i < T; ++i) common += row[i] * m.task_background[s2 * T + i];
      for (std::size_t j = 0; j < T; ++j) o[j] = common + row[j] * m.task_stay[s2 * T + j];
      for (std::uint32_t k = m.task_entry_begin[s2]; k < m.task_entry_begin[s2 + 1]; ++k)
        o[m.task_entry_to[k]] += row[m.task_entry_from[k]] * m.task_entry_value[k];
    }
    double sum = 0.0;
    for (std::size_t j = 0; j < T; ++j) {
      o[j] *= stay;
      predicted_task_[j] += o[j];
      sum += o[j];
    }
    predicted_subtask_[s2] += sum;
  }
  if (restart) {
    for (std::size_t s2 = 0; s2 < S; ++s2) {
      const double* init = &m.subtask_init[s2 * T];
      double* o = &next_[std::size_t{start_[s2]} * T];
      double sum = 0.0;
      for (std::size_t j = 0; j < T; ++j) {
        const double v = restart_weight_[j] * init[j];
        o[j] += v;
        predicted_task_[j] += v;
        sum += v;
      }
      predicted_subtask_[s2] += sum;
    }
  }
  std::swap(predicted_, next_);
  normalise_prediction();
}

void ContextFilter::subtask_joint(double* joint) const {
  std::fill(joint, joint + S_ * T_, 0.0);
  // After a slice next_ holds that slice's prior (the prediction the update weighed), as propagate() left it.
  const std::vector<double>& prior = slices_ == 0 ? predicted_ : next_;
  for (std::size_t c = 0; c < C_; ++c) {
    const double w = slices_ == 0 ? 1.0 : weight_[sub_[c]];
    double* o = joint + std::size_t{sub_[c]} * T_;
    for (std::size_t i = 0; i < T_; ++i) o[i] += prior[c * T_ + i] * w;
  }
}

void ContextFilter::finish_prediction() {
  std::fill(predicted_task_.begin(), predicted_task_.end(), 0.0);
  std::fill(predicted_subtask_.begin(), predicted_subtask_.end(), 0.0);
  for (std::size_t c = 0; c < C_; ++c) {
    const double* p = &predicted_[c * T_];
    double row = 0.0;
    for (std::size_t i = 0; i < T_; ++i) {
      predicted_task_[i] += p[i];
      row += p[i];
    }
    predicted_subtask_[sub_[c]] += row;
  }
  normalise_prediction();
}

void ContextFilter::normalise_prediction() {
  double mass = 0.0;
  for (double v : predicted_task_) mass += v;
  // Normalised, so that the next update needs no predicted mass.
  const double scale = mass > 0.0 ? 1.0 / mass : 0.0;
  for (double& v : predicted_) v *= scale;
  for (double& v : predicted_task_) v *= scale;
  for (double& v : predicted_subtask_) v *= scale;
}

}  // namespace taskrec::dbn

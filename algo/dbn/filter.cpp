#include "algo/dbn/filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "algo/dbn/context_filter.hpp"
#include "algo/dbn/transition.hpp"

namespace taskrec::dbn {

TaskFilter::TaskFilter(const TaskModel& model, Engine engine, FilterOptions options)
    : model_(model), engine_(engine), options_(options) {
  const std::size_t T = model.tasks(), S = model.subtasks();
  single_ = model.precision == Precision::kSingle;
  joint_.assign(S * T, 0.0);
  task_.assign(T, 0.0);
  subtask_.assign(S, 0.0);
  if (single_) {
    predicted_f_.assign(S * T, 0.0f);
    next_f_.assign(S * T, 0.0f);
    weight_f_.assign(S, 0.0f);
    task_f_.assign(T, 0.0f);
    subtask_f_.assign(S, 0.0f);
  } else {
    predicted_.assign(S * T, 0.0);
    next_.assign(S * T, 0.0);
  }
  predicted_task_.assign(T, 0.0);
  predicted_subtask_.assign(S, 0.0);
  likelihood_.assign(S, 0.0);
  weight_.assign(S, 0.0);
  background_.assign(T, 0.0);
  object_likelihood_.assign(model.objects(), 0.0);
  action_likelihood_.assign(model.actions(), 0.0);
  if (engine == Engine::kExact && !model.contexts.empty()) {
    context_ = std::make_unique<ContextFilter>(model, options);
  } else if (options_.joint_table) {
    build_joint_table(model, table_);
  }
  if (table_.states) {
    predicted_.assign(table_.stride, 0.0);
    next_.assign(table_.stride, 0.0);
  }
  reset();
}

TaskFilter::TaskFilter(TaskFilter&&) noexcept = default;
TaskFilter::~TaskFilter() = default;

void TaskFilter::copy_context_marginals() {
  const ContextFilter& c = *context_;
  std::copy(c.task_belief().begin(), c.task_belief().end(), task_.begin());
  std::copy(c.subtask_belief().begin(), c.subtask_belief().end(), subtask_.begin());
  std::copy(c.predicted_tasks().begin(), c.predicted_tasks().end(), predicted_task_.begin());
  std::copy(c.predicted_subtasks().begin(), c.predicted_subtasks().end(), predicted_subtask_.begin());
  slices_ = c.slices();
  log_likelihood_ = c.log_likelihood();
  inconsistent_count_ = c.inconsistent_count();
  joint_pending_ = true;
}

void TaskFilter::reset() {
  if (context_) {
    context_->reset();
    copy_context_marginals();
    return;
  }
  const std::size_t T = model_.tasks(), S = model_.subtasks();
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t i = 0; i < T; ++i) joint_[s * T + i] = model_.initial(i, s);
  if (single_) {
    std::copy(joint_.begin(), joint_.end(), predicted_f_.begin());
  } else {
    std::copy(joint_.begin(), joint_.end(), predicted_.begin());
  }
  marginals(model_, joint_.data(), predicted_task_.data(), predicted_subtask_.data());
  predicted_mass_ = 1.0;
  joint_pending_ = false;
  std::copy(predicted_task_.begin(), predicted_task_.end(), task_.begin());
  std::copy(predicted_subtask_.begin(), predicted_subtask_.end(), subtask_.begin());
  slices_ = 0;
  log_likelihood_ = 0.0;
  inconsistent_count_ = 0;
}

namespace {

// slice_likelihood(), inlined into TaskFilter::update(), whose step on small models is a few hundred
// nanoseconds: a call there costs a measurable share of it.
[[gnu::always_inline]] inline UpdateResult likelihood_of(const TaskModel& model, const Evidence& e,
                                                         double evidence_floor, const double* predicted_subtask,
                                                         double* object_likelihood, double* action_likelihood,
                                                         double* likelihood, double& z) {
  UpdateResult result;
  const std::size_t S = model.subtasks();
  if (e.objects != model.objects() || e.actions != model.actions() || e.check() != Status::kOk) {
    result.status = Status::kInvalidArgument;
    return result;
  }
  // Normalised evidence, so that the floor has one meaning whatever scale the caller used.
  double object_sum = 0.0, action_sum = 0.0;
  for (std::size_t o = 0; o < e.objects; ++o) object_sum += e.object[o];
  for (std::size_t a = 0; a < e.actions; ++a) action_sum += e.action[a];
  model.object_channel.likelihood(e.object.data(), object_likelihood);
  model.action_channel.likelihood(e.action.data(), action_likelihood);
  // Normalised once per label rather than once per subtask: the same quotients, fewer divisions.
  for (std::size_t o = 0; o < e.objects; ++o) object_likelihood[o] /= object_sum;
  for (std::size_t a = 0; a < e.actions; ++a) action_likelihood[a] /= action_sum;
  const std::uint16_t* subtask_object = model.subtask_object.data();
  const std::uint16_t* subtask_action = model.subtask_action.data();
  z = 0.0;
  for (std::size_t s = 0; s < S; ++s) {
    likelihood[s] = object_likelihood[subtask_object[s]] * action_likelihood[subtask_action[s]];
    z += likelihood[s] * predicted_subtask[s];
  }
  result.evidence_probability = z;
  if (!(z >= evidence_floor)) {
    result.inconsistent = true;
    z = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
      likelihood[s] += evidence_floor;
      z += likelihood[s] * predicted_subtask[s];
    }
  }
  return result;
}

}  // namespace

UpdateResult slice_likelihood(const TaskModel& model, const Evidence& e, double evidence_floor,
                              const double* predicted_subtask, double* object_likelihood, double* action_likelihood,
                              double* likelihood, double& z) {
  return likelihood_of(model, e, evidence_floor, predicted_subtask, object_likelihood, action_likelihood, likelihood, z);
}

UpdateResult TaskFilter::update(const Evidence& e) {
  if (context_) {
    const UpdateResult r = context_->update(e);
    if (r.status == Status::kOk) copy_context_marginals();
    return r;
  }
  const std::size_t S = model_.subtasks();
  double z = 0.0;
  const UpdateResult result = likelihood_of(model_, e, options_.evidence_floor, predicted_subtask_.data(),
                                            object_likelihood_.data(), action_likelihood_.data(), likelihood_.data(), z);
  if (result.status != Status::kOk) return result;
  if (result.inconsistent) ++inconsistent_count_;
  // joint = prediction x likelihood / p(e_t), i.e. the prediction times a weight per subtask; the subtask
  // marginal is the predicted one times the same weight. One pass sums the task marginal and the
  // background term of the next propagation (sparse storage).
  const double scale = 1.0 / (z * predicted_mass_);
  for (std::size_t s = 0; s < S; ++s) {
    weight_[s] = likelihood_[s] * scale;
    subtask_[s] = likelihood_[s] * predicted_subtask_[s] / z;
  }
  // With sparse storage neither engine forms its joint: the exact one propagates the prediction with each
  // predecessor row scaled by its weight as it is gathered, Boyen-Koller (the projection onto the
  // clusters {T} and {S}: the marginals kept, their correlation forgotten) the product of the marginals;
  // belief() forms the joint when asked. Dense storage forms it, since there the scaling would cost a
  // multiplication per table entry instead of one per joint entry.
  const bool exact = engine_ == Engine::kExact;
  if (table_.states) {
    propagate_joint_table(exact);
    std::swap(predicted_, next_);
    joint_pending_ = false;
    log_likelihood_ += std::log(z);
    ++slices_;
    normalise_prediction();
    return result;
  }
  if (single_) {
    // The same step in single precision (sparse storage only): the weights and the marginals the
    // propagation reads rounded to float; the sums it writes are double.
    for (std::size_t s = 0; s < S; ++s) weight_f_[s] = static_cast<float>(weight_[s]);
    weigh(model_, predicted_f_.data(), weight_f_.data(), task_.data(), exact ? background_.data() : nullptr);
    if (exact) {
      propagate_weighted(model_, predicted_f_.data(), weight_f_.data(), next_f_.data(), predicted_task_.data(),
                         predicted_subtask_.data(), background_.data());
    } else {
      for (std::size_t s = 0; s < S; ++s) subtask_f_[s] = static_cast<float>(subtask_[s]);
      for (std::size_t i = 0; i < model_.tasks(); ++i) task_f_[i] = static_cast<float>(task_[i]);
      propagate_product(model_, subtask_f_.data(), task_f_.data(), next_f_.data(), predicted_task_.data(),
                        predicted_subtask_.data());
    }
    std::swap(predicted_f_, next_f_);  // next_f_ keeps the prior of this slice, for belief()
    joint_pending_ = true;
    log_likelihood_ += std::log(z);
    ++slices_;
    normalise_prediction();
    return result;
  }
  const bool form = model_.storage == Storage::kDense;
  weigh(model_, predicted_.data(), weight_.data(), form && exact ? joint_.data() : nullptr, task_.data(),
        exact ? background_.data() : nullptr);
  if (form) {
    const std::size_t T = model_.tasks();
    if (!exact) {
      for (std::size_t s = 0; s < S; ++s)
        for (std::size_t i = 0; i < T; ++i) joint_[s * T + i] = subtask_[s] * task_[i];
    }
    propagate(model_, joint_.data(), next_.data(), predicted_task_.data(), predicted_subtask_.data());
  } else if (exact) {
    propagate_weighted(model_, predicted_.data(), weight_.data(), next_.data(), predicted_task_.data(),
                       predicted_subtask_.data(), background_.data());
  } else {
    propagate_product(model_, subtask_.data(), task_.data(), next_.data(), predicted_task_.data(),
                      predicted_subtask_.data());
  }
  std::swap(predicted_, next_);  // next_ keeps the prior of this slice, for belief()
  joint_pending_ = !form;
  log_likelihood_ += std::log(z);
  ++slices_;
  normalise_prediction();
  return result;
}

void TaskFilter::propagate_joint_table(bool exact) {
  // The belief itself is the product's input, so it is formed here (|T|·|S| products) and belief() has
  // nothing left to do: prior(s, i) * weight(s), the exact posterior, or for Boyen-Koller the product of
  // its marginals.
  const std::size_t T = model_.tasks(), S = model_.subtasks();
  weigh_table(T, S, predicted_.data(), weight_.data(), exact ? nullptr : subtask_.data(), joint_.data(), task_.data());
  propagate_table(table_, T, joint_.data(), next_.data(), predicted_task_.data(), predicted_subtask_.data());
}

std::span<const double> TaskFilter::belief() const {
  if (joint_pending_ && context_) {
    context_->subtask_joint(joint_.data());
    joint_pending_ = false;
  }
  if (joint_pending_) {
    // The products the propagation used: prior(s, i) * weight(s), or subtask(s) * task(i).
    const std::size_t T = model_.tasks(), S = model_.subtasks();
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t i = 0; i < T; ++i) {
        joint_[s * T + i] = engine_ != Engine::kExact ? subtask_[s] * task_[i]
                            : single_           ? static_cast<double>(next_f_[s * T + i]) * weight_[s]
                                                : next_[s * T + i] * weight_[s];
      }
    joint_pending_ = false;
  }
  return joint_;
}

void TaskFilter::normalise_prediction() {
  // Rows sum to one, so the mass is one up to rounding; dividing it out keeps long runs on the simplex.
  double mass = 0.0;
  for (double p : predicted_subtask_) mass += p;
  predicted_mass_ = mass;
  const double inv = 1.0 / mass;
  for (double& p : predicted_subtask_) p *= inv;
  for (double& p : predicted_task_) p *= inv;
}

}  // namespace taskrec::dbn

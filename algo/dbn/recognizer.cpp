#include "algo/dbn/recognizer.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::dbn {

double surprise_of(double p) { return -std::log(std::max(p, 1e-300)); }

TaskRecognizer::TaskRecognizer(const TaskModel& model, const RecognizerOptions& options)
    : options_(options), filter_(model, options.engine, options.filter) {
  corrected_objects_.assign(model.objects(), 0.0);
  corrected_actions_.assign(model.actions(), 0.0);
}

void TaskRecognizer::reset() {
  filter_.reset();
  has_previous_ = false;
  previous_action_ = previous_object_ = -1;
}

StepReport TaskRecognizer::observe(const Evidence& e) {
  StepReport r;
  r.t = filter_.slices();
  if (e.objects != model().objects() || e.actions != model().actions() || e.check() != Status::kOk) {
    r.status = Status::kInvalidArgument;
    return r;
  }
  r.observed_action = e.top_action();
  r.observed_object = e.top_object();
  if (has_previous_ && r.observed_action == previous_action_ && r.observed_object == previous_object_) {
    return r;  // the segmentation rule: the same pair again is not a new slice
  }
  // Correction uses the prediction made after the previous slice (for slice 1, the prior P(S_1)).
  const auto predicted = filter_.predicted_subtasks();
  r.corrected_object = correct(model(), Channel::kObject, predicted, e.object.data(), options_.correction_floor,
                               corrected_objects_.data());
  r.corrected_action = correct(model(), Channel::kAction, predicted, e.action.data(), options_.correction_floor,
                               corrected_actions_.data());
  r.update = filter_.update(e);
  r.status = r.update.status;
  if (r.status != Status::kOk) return r;
  r.accepted = true;
  r.t = filter_.slices();
  r.surprise = surprise_of(r.update.evidence_probability);
  r.deviation = r.surprise > options_.deviation_threshold;
  has_previous_ = true;
  previous_action_ = r.observed_action;
  previous_object_ = r.observed_object;
  const auto tasks = filter_.task_belief();
  double best = -1.0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i] > best) {
      best = tasks[i];
      r.recognized = static_cast<long>(i);
    }
  }
  if (!(best > options_.recognized_threshold)) r.recognized = -1;
  return r;
}

}  // namespace taskrec::dbn

#pragma once
// The task recognition and prediction module of the paper's Fig. 1, one object a slice:
// segmentation rule -> correction by the previous prediction -> filter update -> recognition -> the
// prediction for the next slice. The DBN tool and the runtime loop both run it, so their `step` events
// are the same. Allocates in the constructor only.
#include <cstddef>
#include <vector>

#include "algo/dbn/correction.hpp"
#include "algo/dbn/filter.hpp"

namespace taskrec::dbn {

struct RecognizerOptions {
  Engine engine = Engine::kExact;
  FilterOptions filter;
  double recognized_threshold = 0.6;  // a task counts as recognised above this probability
  double report_threshold = 0.05;     // outputs list subtasks above this probability
  double correction_floor = 0.01;     // see correction.hpp
  // A step whose surprise -ln p(e_t | e_1..t-1) exceeds this is a `deviation` (an execution error: a step
  // left out, two swapped, one of another task). `taskrec-dbn train` calibrates it on the training data.
  double deviation_threshold = 4.6;   // -ln 0.01
};

// The surprise of an evidence probability, -ln p, with p floored at 1e-300 (an impossible step is very
// surprising, not infinitely).
double surprise_of(double evidence_probability);

struct StepReport {
  bool accepted = false;     // false: the segmentation rule skipped it, or the evidence was rejected
  Status status = Status::kOk;
  std::size_t t = 0;         // the slice: of this step when accepted, of the last accepted one otherwise
  long observed_action = -1;  // the top label of the evidence, -1 for unknown (no single largest value)
  long observed_object = -1;
  long recognized = -1;      // the task above the recognition threshold, or -1
  Corrected corrected_action;
  Corrected corrected_object;
  UpdateResult update;
  double surprise = 0.0;     // -ln p(e_t | e_1..t-1) of an accepted step
  bool deviation = false;    // surprise > deviation_threshold
};

class TaskRecognizer {
 public:
  TaskRecognizer(const TaskModel& model, const RecognizerOptions& options);

  void reset();
  StepReport observe(const Evidence& evidence);

  const TaskModel& model() const { return filter_.model(); }
  const RecognizerOptions& options() const { return options_; }
  const TaskFilter& filter() const { return filter_; }
  // The corrected distributions of the last accepted step.
  const std::vector<double>& corrected_objects() const { return corrected_objects_; }
  const std::vector<double>& corrected_actions() const { return corrected_actions_; }

 private:
  RecognizerOptions options_;
  TaskFilter filter_;
  bool has_previous_ = false;
  long previous_action_ = -1, previous_object_ = -1;
  std::vector<double> corrected_objects_, corrected_actions_;
};

}  // namespace taskrec::dbn

#pragma once
// Object and action correction (paper III-C.2). The prediction made at the previous slice gives every
// subtask a probability; the coefficient of a label is the sum over the subtasks that contain it. The
// corrected distribution is coefficient x classifier output, normalised; its largest entry is the label.
// A floor on the coefficients keeps a label that the prediction missed but the classifier saw confidently
// from being zeroed: with floor f the coefficient is max(coefficient, f).
#include <cstddef>
#include <span>

#include "algo/dbn/task_model.hpp"

namespace taskrec::dbn {

enum class Channel : unsigned char { kObject, kAction };

struct Corrected {
  long label = -1;   // the corrected label, -1 when the evidence is empty
  double p = 0.0;    // its corrected probability
};

// predicted_subtasks: p(S_t | e_1..t-1), |S| entries. evidence: the classifier's vector over the
// channel's labels. out (optional): the whole corrected distribution, labels entries. No allocation.
Corrected correct(const TaskModel& model, Channel channel, std::span<const double> predicted_subtasks,
                  const double* evidence, double floor, double* out = nullptr);

}  // namespace taskrec::dbn

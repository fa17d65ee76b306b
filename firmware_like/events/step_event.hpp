#pragma once
// The `step` and `skip` events: the project's event contract, written by `taskrec-dbn filter` and by the
// runtime alike (README, "Events"). Fields may be added; none may change meaning.
//
// {"type":"step","seq":0,"t":3,"observed":{"action":"take","object":"tea_box"},
//  "task":{"prepare_tea":0.995,...},            every task, in vocabulary order
//  "recognized":"prepare_tea",                  null below the recognition threshold
//  "subtask":[{"subtask":"take tea_box","action":"take","object":"tea_box","p":0.99}],  belief, above the
//                                               report threshold, most probable first
//  "next":[...],                                the one-step prediction made after this step, same form
//  "corrected":{"action":{"label":"take","p":0.99},"object":{"label":"tea_box","p":0.99}},
//  "inconsistent":false,"evidence_p":0.93,"log_likelihood":-1.2,
//  "surprise":0.07,"deviation":false,           -ln evidence_p; above the model's deviation threshold
//  "unknown":0.0}                               p(none of the known tasks), 0 without a background task
// {"type":"skip","seq":4,"t":3,"observed":{...}}   the segmentation rule skipped an unchanged pair
#include <cstddef>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/events/json_writer.hpp"

namespace taskrec::events {

// Writes one event for `report` (a step, a skip, or nothing for rejected evidence: returns false).
// seq < 0 omits the sequence number. No allocation.
bool write_step_event(JsonWriter& w, const dbn::TaskRecognizer& recognizer, const dbn::StepReport& report,
                      long long seq);

// Writes the subtasks of `p` above `threshold`, most probable first, at most kMaxReportedSubtasks, as a
// JSON array of {"subtask","action","object","p"}. No allocation.
void write_subtask_list(JsonWriter& w, const dbn::TaskModel& model, const double* p, double threshold);

}  // namespace taskrec::events

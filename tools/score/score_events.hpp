#pragma once
// Scoring a run's observations from its events (events.jsonl) against a ground truth: the recording's
// (truth.txt, through hal::ReplayRecording) or the scenario's (the simulator's choreography). The same
// ObservationScorer as taskrec's summary (firmware_like/score/), fed in the same order: the truth of every
// frame up to the one an observation was made at, then the observation; the step or skip event after it
// says whether the DBN accepted it and with which corrected labels.
#include <cstdint>
#include <string>
#include <vector>

#include "algo/dbn/task_model.hpp"
#include "firmware_like/score/observation_scorer.hpp"
#include "hal/ground_truth.hpp"

namespace taskrec::tools {

struct ScoredObservation {
  std::uint64_t frame = 0, start_frame = 0, end_frame = 0;
  std::string source, action, object;             // as the event has them
  score::ObservationScorer::Verdict verdict;       // the true gesture and object, and whether it was right
  bool accepted = false;
  std::string corrected_action, corrected_object;  // the DBN's, when accepted
};

struct EventScores {
  score::ObservationScores scores;
  std::vector<ScoredObservation> observations;  // the real perception's, in order
  std::uint64_t frames = 0;                     // truth frames recorded (0 .. the run's last frame)
};

// `lines`: the events, one JSON object a line; `file` names them in errors. Throws std::runtime_error with
// "FILE:LINE: what" on a line that is not a JSON object or an observation without its fields.
EventScores score_events(const std::vector<std::string>& lines, const std::string& file, const dbn::TaskModel& model,
                         hal::GroundTruthSource& truth);

}  // namespace taskrec::tools

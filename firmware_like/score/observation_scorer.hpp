#pragma once
// Scoring the observations against the simulator's ground truth, outside the loop (the loop only forwards
// the truth into its events and recordings): the truth of recent frames, and per observation the true
// gesture of the frames it spans. An observation is right when the true gesture with the observed action
// overlaps it and its object is the observed one. Fed by taskrec after each cycle (score/loop_scoring.hpp)
// and by taskrec-score from events.jsonl (tools/score/).
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "algo/dbn/task_model.hpp"
#include "algo/static_vector.hpp"
#include "hal/frame.hpp"
#include "hal/ground_truth.hpp"

namespace taskrec::score {

struct ObservationScores {
  std::size_t scored = 0;         // observations with a ground truth to compare with
  std::size_t correct = 0;
  std::size_t action_correct = 0, object_correct = 0;
  std::size_t corrected_correct = 0;  // right after the DBN's correction of the action and the object
  std::size_t true_subtasks = 0;  // subtask gestures the person really performed
};

class ObservationScorer {
 public:
  // Frames of truth kept: longer than any gesture and its report delay.
  static constexpr std::size_t kTruthFrames = 512;
  // The truth's gestures and objects as the model's labels, by name (-1 for a name the model lacks).
  void init(const dbn::TaskModel& model, const hal::GroundTruthSource& truth);
  // The frame's truth.
  void record(std::uint64_t frame, const hal::GroundTruth& truth);
  struct Verdict {
    bool scored = false;
    int gesture = -1, object = -1;  // the true gesture and its object (truth indices)
    long action = -1, model_object = -1;  // as the model's labels
    bool correct = false;
  };
  // Scores an observation of frames [start, end] with the model's labels `action`, `object`.
  Verdict score(std::uint64_t start, std::uint64_t end, long action, long object);
  // After the DBN's correction: the corrected labels of a scored observation.
  void corrected(const Verdict& v, long action, long object);
  const ObservationScores& scores() const { return scores_; }

 private:
  struct Row {
    int gesture = -1, object = -1;
  };
  Ring<Row, kTruthFrames> ring_;
  std::array<long, hal::kGestures> action_of_{};
  std::array<long, capacity::kMaxObjects> object_of_{};
  std::size_t objects_ = 0;
  int last_action_ = -1, last_object_ = -1;
  ObservationScores scores_;
};

}  // namespace taskrec::score

#pragma once
// Scoring the observations against the simulator's ground truth (when the HAL has one): the truth of recent
// frames, and per observation the true gesture of the frames it spans. An observation is right when the
// true gesture with the observed action overlaps it and its object is the observed one.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/static_vector.hpp"
#include "hal/frame.hpp"
#include "hal/ground_truth.hpp"

namespace taskrec::loop {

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
  // `action_of` maps a hal::Gesture to the model's action (-1 none); `object_of` a truth object index to
  // the model's object (-1 none), for `objects` of them.
  void init(const long* action_of, const long* object_of, std::size_t objects);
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
  const long* action_of_ = nullptr;
  const long* object_of_ = nullptr;
  std::size_t objects_ = 0;
  int last_action_ = -1, last_object_ = -1;
  ObservationScores scores_;
};

}  // namespace taskrec::loop

#include "firmware_like/score/observation_scorer.hpp"

#include "firmware_like/io/model_config.hpp"

namespace taskrec::score {

void ObservationScorer::init(const dbn::TaskModel& model, const hal::GroundTruthSource& truth) {
  const std::size_t objects = truth.object_count();
  objects_ = objects < capacity::kMaxObjects ? objects : capacity::kMaxObjects;
  for (std::size_t k = 0; k < objects_; ++k) object_of_[k] = io::find_name(model.object_names, truth.object_name(k));
  for (std::size_t g = 0; g < hal::kGestures; ++g) action_of_[g] = io::find_name(model.action_names, hal::kGestureNames[g]);
  ring_.clear();
  last_action_ = last_object_ = -1;
  scores_ = ObservationScores{};
}

void ObservationScorer::record(std::uint64_t frame, const hal::GroundTruth& truth) {
  Row& row = ring_.put(frame);
  row.gesture = static_cast<int>(truth.gesture);
  row.object = truth.gesture_object;
  if (truth.subtask_action >= 0 && (truth.subtask_action != last_action_ || truth.subtask_object != last_object_)) {
    last_action_ = truth.subtask_action;
    last_object_ = truth.subtask_object;
    ++scores_.true_subtasks;
  }
}

ObservationScorer::Verdict ObservationScorer::score(std::uint64_t start, std::uint64_t end, long action, long object) {
  // The true gesture of the frames the detection spans that has the observed action, else the one at its
  // middle frame: a detection is right when it overlaps the true gesture and has its label.
  Verdict v;
  const Row* t = ring_.at((start + end) / 2);
  const std::uint64_t first = end >= start + kTruthFrames ? end - kTruthFrames + 1 : start;
  for (std::uint64_t f = first; f <= end; ++f) {
    const Row* r = ring_.at(f);
    if (r && r->gesture >= 0 && action_of_[static_cast<std::size_t>(r->gesture)] == action) {
      t = r;
      break;
    }
  }
  if (!t) return v;
  v.scored = true;
  v.gesture = t->gesture;
  v.object = t->object;
  v.action = action_of_[static_cast<std::size_t>(t->gesture)];
  v.model_object = t->object >= 0 && static_cast<std::size_t>(t->object) < objects_
                       ? object_of_[static_cast<std::size_t>(t->object)]
                       : -1;
  const bool action_ok = v.action >= 0 && v.action == action;
  const bool object_ok = v.model_object >= 0 && v.model_object == object;
  ++scores_.scored;
  scores_.action_correct += action_ok;
  scores_.object_correct += object_ok;
  scores_.correct += action_ok && object_ok;
  v.correct = action_ok && object_ok;
  return v;
}

void ObservationScorer::corrected(const Verdict& v, long action, long object) {
  scores_.corrected_correct += action == v.action && object == v.model_object && v.action >= 0 && v.model_object >= 0;
}

}  // namespace taskrec::score

#include "firmware_like/score/loop_scoring.hpp"

#include <algorithm>
#include <cstring>
#include <iomanip>

namespace taskrec::score {

void LoopScoring::init(const loop::Runtime& rt, const hal::GroundTruthSource* truth) {
  active_ = truth != nullptr && rt.model() != nullptr && std::strcmp(rt.perception(), "real") == 0;
  next_ = missed_ = 0;
  if (active_) scorer_.init(*rt.model(), *truth);
}

void LoopScoring::after_cycle(const loop::Runtime& rt) {
  if (!active_) return;
  const loop::CycleData& c = rt.data();
  if (c.frame_ok && c.truth_ok) scorer_.record(c.frame.number, c.truth);
  take_observations(rt);
}

void LoopScoring::take_observations(const loop::Runtime& rt) {
  if (!active_) return;
  const loop::ObservationLog& log = rt.observed();
  for (; next_ < log.count; ++next_) {
    const loop::ObservationRecord* r = log.at(next_);
    if (!r) {
      ++missed_;
      continue;
    }
    const ObservationScorer::Verdict v = scorer_.score(r->start_frame, r->end_frame, r->action, r->object);
    if (v.scored && r->accepted) scorer_.corrected(v, r->corrected_action, r->corrected_object);
  }
}

void write_summary(std::ostream& s, const ObservationScores& ob) {
  if (ob.true_subtasks == 0 && ob.scored == 0) return;
  const std::size_t den = std::max(ob.true_subtasks, ob.scored);
  s << "; right " << ob.correct << " of " << den << " true subtasks (" << std::setprecision(3)
    << 100.0 * static_cast<double>(ob.correct) / static_cast<double>(den) << " %; actions " << ob.action_correct
    << ", objects " << ob.object_correct << "); after the DBN's correction " << ob.corrected_correct << " ("
    << 100.0 * static_cast<double>(ob.corrected_correct) / static_cast<double>(den) << " %)";
}

}  // namespace taskrec::score

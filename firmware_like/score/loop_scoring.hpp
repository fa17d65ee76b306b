#pragma once
// taskrec's scoring of a run's observations against the HAL's ground truth, outside the loop: after each
// cycle the frame's truth (the one the loop read and forwarded into its events) and the cycle's new
// observation records (Runtime::observed()) go to the ObservationScorer; after finish(), the last records.
// Host-side, between cycles: what it does is not the loop's (its time, its allocations).
#include <cstdint>
#include <ostream>

#include "firmware_like/loop/runtime.hpp"
#include "firmware_like/score/observation_scorer.hpp"

namespace taskrec::score {

class LoopScoring {
 public:
  // Scores only with a truth source, a task model and real perception; otherwise active() stays false.
  void init(const loop::Runtime& rt, const hal::GroundTruthSource* truth);
  bool active() const { return active_; }
  // After Runtime::cycle(): the cycle's truth, then its observations.
  void after_cycle(const loop::Runtime& rt);
  // After Runtime::finish(): the observations the end of the stream gave.
  void after_finish(const loop::Runtime& rt) { take_observations(rt); }
  const ObservationScores& scores() const { return scorer_.scores(); }
  // Observations older than the log's capacity that were made before they could be read (0 when read
  // after every cycle).
  std::uint64_t missed() const { return missed_; }

 private:
  void take_observations(const loop::Runtime& rt);
  ObservationScorer scorer_;
  bool active_ = false;
  std::uint64_t next_ = 0, missed_ = 0;
};

// "; right C of N true subtasks (P %; actions A, objects O); after the DBN's correction K (Q %)", N the
// larger of the true subtasks and the scored observations (a missed or an extra one counts against it);
// nothing without a truth to compare with.
void write_summary(std::ostream& out, const ObservationScores& scores);

}  // namespace taskrec::score

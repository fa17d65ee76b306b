#pragma once
// Gesture spotting on a continuous stream: one event per execution of a gesture, with its start
// and end frame and an n-best list, from a Viterbi pass over a network of all models (Lee and Kim 1999,
// Section 4): every gesture HMM and the threshold (filler) model hang between one hub state; a path leaves
// the hub into the first state of a gesture or into any filler state and returns to it from a gesture's
// last state or from the filler. Unlike the sliding window, a gesture may start at any frame, so a window
// that holds the end of one gesture and the start of the next does not have to be explained by one model.
//
// Per frame, O(all states): log emissions (the same Gaussians as the recogniser), the left-to-right steps,
// the ergodic filler through the best and second-best leaving scores, the hub. Each gesture state carries
// the frame at which its path entered the gesture (its start). The end-point rule: a frame is a candidate
// of gesture g while the best state of the whole network is g's last state; a run of candidates of one
// (g, start) is one execution, reported once another path (another gesture, another start of g, the
// filler) has led for more than `release_frames` frames in a row: start = the path's entry frame, end =
// the last frame its last state led. While the lead goes back to an earlier state of the same path (one
// stroke of a cut), or returns to the path within release_frames, the run stays open. The idle gesture (rest) competes but is never reported; runs shorter than
// `min_frames` from start to end are dropped. The filler's emissions get `threshold_bias` nats per frame
// (GestureRecognizer::set_calibration). The n-best of an event: the last-state scores of every gesture and
// the filler's best at the end frame, divided by temperature x (end - start + 1) (exact when 0), softmaxed.
// Fixed arrays; nothing allocates.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/actions/features.hpp"
#include "algo/actions/hmm.hpp"
#include "algo/actions/recognizer.hpp"
#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

struct SpotterOptions {
  int idle_gesture = -1;          // model index never reported as an event (rest), -1 none
  std::size_t min_frames = 8;     // [1, 1000] shortest execution reported, start to end
  std::size_t release_frames = 4; // [0, 30] frames another path may lead before the run is closed
  double threshold_bias = 0;      // nats per frame added to the filler's emissions, [-50, 50]
  double temperature = 0;         // nats per frame of the event's n-best (0: exact posterior)
  // Non-maximum suppression: two executions whose [start, end] overlap by more than this fraction of the
  // shorter one are one gesture seen twice (a low-confidence take inside the release after a pour); the
  // more confident is kept. [0, 1], 1 turns it off. An execution is held back until no run in progress
  // overlaps it and `hold_frames` more frames have passed, so events come later by up to that much.
  double suppress_overlap = 0.5;
  std::size_t hold_frames = 8;    // [0, 120]
  // Nats charged when a path enters a gesture or the filler from the hub: an insertion penalty (as a speech
  // recogniser's word insertion penalty), so that the network does not explain the end of one execution by
  // the start of another gesture (the slow return of a short take read as the start of a pour). Entering the
  // idle gesture is free: between two gestures the path rests. [0, 1000], 0 none.
  double entry_penalty = 0;
};

struct GestureEvent {
  int gesture = -1;                  // model index
  std::uint64_t start_frame = 0;     // the frame the path entered the gesture
  std::uint64_t end_frame = 0;       // the last frame its last state led the network
  std::uint64_t reported_frame = 0;  // the frame whose push() reported it
  double confidence = 0;             // nbest[0].p
  double p_no_gesture = 0;           // the filler's share
  std::array<GestureScore, capacity::kMaxGestures> nbest{};  // decreasing p, `count` of them
  std::size_t count = 0;
};

class GestureSpotter {
 public:
  // Copies what it needs of the models (validated, same dims). kInvalidArgument / kCapacityExceeded.
  Status configure(const GaussianHmm* models, std::size_t count, const SpotterOptions& options);
  void reset();
  // Feeds frame `frame` (increasing); features with status != kOk are marginalised (no evidence).
  // Returns true when an execution ended; `event` then holds it.
  bool push(std::uint64_t frame, const MotionFeatures& features, GestureEvent& event);
  // Ends a run in progress (end of the stream). Call until it returns false: an execution held back for
  // the suppression and the run in progress may both be due.
  bool flush(GestureEvent& event);
  // An execution in progress or held back for the overlap suppression: an event may still come for the
  // frames seen so far (a run of the idle gesture, never reported, does not count).
  bool busy() const { return (active_ && label_ != options_.idle_gesture) || held_; }
  // The network's view of the frame last pushed: per gesture the best score of its states, and the
  // filler's, divided by temperature x (frames since the leading path entered its gesture, at least
  // min_frames) and softmaxed; state kGesture when a gesture state leads (best = it), kRejected when the
  // filler leads, kFilling before the first frame. An alternative to the window's n-best as soft evidence.
  const Recognition& current() const { return current_; }

 private:
  static constexpr std::size_t kStates = capacity::kMaxThresholdStates;
  bool close(GestureEvent& event);
  void fill_event(GestureEvent& event) const;
  // Takes a closed execution into the suppression: true with `event` set when an earlier held-back one is
  // released by it.
  bool offer(const GestureEvent& closed, std::uint64_t frame, GestureEvent& event);
  bool overlapping(std::uint64_t a0, std::uint64_t a1, std::uint64_t b0, std::uint64_t b1) const;

  std::size_t count_ = 0;
  std::size_t total_ = 0;  // gesture states; the filler has as many, mirroring them
  std::size_t dims_ = 0;
  SpotterOptions options_{};
  std::array<std::size_t, capacity::kMaxGestures> offset_{}, states_{};
  std::array<double, capacity::kMaxGestures> final_stay_{}, final_exit_{};  // log, of each last state
  std::array<std::uint8_t, kStates> owner_{};
  std::array<double, kStates> log_stay_{}, log_next_{};   // left-to-right steps (log), -inf none
  std::array<double, kStates> filler_stay_{}, filler_leave_{};  // log a_kk, log (1 - a_kk) / (N - 1)
  std::array<double, kStates> filler_exit_{};                   // log (1 - a_kk), used for the best leaver
  EmissionTable emissions_;  // every state's log emission, with its constants computed once
  // Viterbi scores (log, renormalised so the best is 0 every frame) and each gesture state's start frame.
  std::array<double, kStates> gesture_{}, filler_{};
  std::array<std::uint64_t, kStates> start_{};
  double hub_ = 0;
  bool started_ = false;
  // The candidate run.
  bool active_ = false;
  int label_ = -1;
  std::uint64_t run_start_ = 0, run_end_ = 0;
  std::size_t away_ = 0;  // frames in a row another path has led
  std::array<double, capacity::kMaxGestures> end_scores_{};  // last-state scores at run_end_
  double end_filler_ = 0;
  // The execution held back for the suppression.
  bool held_ = false;
  GestureEvent held_event_{};
  std::uint64_t held_since_ = 0;  // the frame it was closed (or last replaced)
  GestureEvent closed_{};
  Recognition current_{};
};

}  // namespace taskrec::actions

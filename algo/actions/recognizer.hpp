#pragma once
// Sliding-window gesture recognition (paper Section III-B): every frame, each gesture HMM and a threshold
// model score the last `window` frames with the scaled forward algorithm; the posterior over {gestures,
// non-gesture} with equal priors gives an n-best list. The threshold model (Lee and Kim 1999) is ergodic
// over every state of every gesture, keeping each state's emission and self-transition and leaving it
// uniformly to any other state: it explains any sequence of gesture fragments about as well as a gesture
// model, but a real gesture better by its model, so a motion that is no gesture is rejected.
//
// The log emissions of each frame are computed once, when the frame arrives, into a ring buffer; a frame then
// costs O(window x states) per model. Nothing allocates after configure(); the object is large (the emission
// cache), so create it once at init.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/actions/features.hpp"
#include "algo/actions/hmm.hpp"
#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

struct GestureScore {
  std::uint8_t gesture = 0;  // index of the model passed to configure()
  double p = 0;              // posterior among the gestures and the threshold model
  double log_likelihood = 0;
};

enum class RecognitionState : std::uint8_t {
  kFilling,         // fewer than `window` frames seen since configure() or reset()
  kGesture,         // the best gesture beats the threshold model
  kRejected,        // the threshold model wins: no gesture
  kLowConfidence,   // too many frames of the window have no features (missing or NaN joints)
};

struct Recognition {
  RecognitionState state = RecognitionState::kFilling;
  int best = -1;                     // the recognised gesture, -1 unless state == kGesture
  double confidence = 0;             // p of the best gesture when state == kGesture, else 0
  double p_no_gesture = 0;           // the threshold model's posterior
  std::size_t missing_frames = 0;    // frames of the window without features
  std::array<GestureScore, capacity::kMaxGestures> nbest{};  // by decreasing p, `count` of them
  std::size_t count = 0;
};

class GestureRecognizer {
 public:
  // Copies the models (validated); builds the threshold model. kCapacityExceeded when there are too many
  // models, states or frames; kInvalidArgument when the models disagree on dims or one is invalid.
  Status configure(const GaussianHmm* models, std::size_t count, std::size_t window);
  void reset();

  // Adds one frame (features with status != kOk count as missing) and scores the window.
  const Recognition& push(const MotionFeatures& features);
  const Recognition& last() const { return result_; }

  std::size_t gestures() const { return count_; }
  std::size_t window() const { return window_; }

  // Largest share of missing frames in a window that still gives a recognition.
  static constexpr double kMaxMissingShare = 0.2;

 private:
  double threshold_log_likelihood(std::size_t n) const;
  double cached(std::size_t age_from_oldest, std::size_t state) const;

  std::array<GaussianHmm, capacity::kMaxGestures> models_{};
  std::size_t count_ = 0;
  std::size_t window_ = 0;
  std::array<std::size_t, capacity::kMaxGestures> offset_{};  // first threshold state of each model
  std::size_t total_states_ = 0;
  std::array<double, capacity::kMaxThresholdStates> self_{};  // self-transition of each state
  // Log emissions of each frame of the window for every state of every model (0 for a missing frame).
  std::array<std::array<double, capacity::kMaxThresholdStates>, capacity::kMaxWindowFrames> log_b_{};
  std::array<bool, capacity::kMaxWindowFrames> missing_{};
  std::size_t head_ = 0;    // where the next frame goes
  std::size_t filled_ = 0;  // frames in the window
  Recognition result_{};
};

}  // namespace taskrec::actions

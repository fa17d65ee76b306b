#pragma once
// Sliding-window gesture recognition (paper Section III-B): every frame, each gesture HMM and a threshold
// model score the last `window` frames with the scaled forward algorithm; the posterior over {gestures,
// non-gesture} with equal priors gives an n-best list. The threshold model (Lee and Kim 1999) is ergodic
// over every state of every gesture, keeping each state's emission and self-transition and leaving it
// uniformly to any other state: it explains any sequence of gesture fragments about as well as a gesture
// model, but a real gesture better by its model, so a motion that is no gesture is rejected.
//
// The emissions of each frame are computed once, when the frame arrives, into a ring buffer, as
// exp(log b - shift) with one shift per model and frame (its largest log emission) and, for the threshold
// model, one per frame (the largest over all models); a frame then costs O(window x states) multiply-adds per
// model and no exp. A model whose reachable states all fall more than ~745 nats below its best state in some
// frame gets likelihood 0 (it could not win that window anyway unless every model did: then kLowConfidence).
// Nothing allocates after configure(); the object is large (the caches), so create it once at init.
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
  double log_likelihood_no_gesture = 0;  // the threshold model's, before threshold_bias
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

  // Calibration (docs/actions.md, "Threshold model calibration"), both chosen on training data by
  // taskrec-train-gestures and stored in config/gestures.yaml:
  //   threshold_bias: nats per frame added to the threshold model's log-likelihood (the log of a prior weight
  //     per frame): > 0 rejects more, < 0 lets more pass. A gesture is reported when its log-likelihood beats
  //     the threshold model's + threshold_bias x (frames of the window with features). Default 0.
  //   temperature: nats per frame; the n-best probabilities are the posterior with every log-likelihood
  //     divided by temperature x (frames with features), so they stay soft whatever the window length
  //     (soft evidence for the DBN). 0 (the default) keeps the exact posterior of the models.
  // kInvalidArgument for a non-finite bias or a negative or non-finite temperature (nothing changes).
  Status set_calibration(double threshold_bias, double temperature);
  double threshold_bias() const { return threshold_bias_; }
  double temperature() const { return temperature_; }

  std::size_t gestures() const { return count_; }
  std::size_t window() const { return window_; }

  // Largest share of missing frames in a window that still gives a recognition.
  static constexpr double kMaxMissingShare = 0.2;

 private:
  double gesture_log_likelihood(std::size_t g) const;
  double threshold_log_likelihood() const;
  std::size_t slot(std::size_t age_from_oldest) const { return (oldest_ + age_from_oldest) % window_; }

  std::array<GaussianHmm, capacity::kMaxGestures> models_{};
  std::size_t count_ = 0;
  std::size_t window_ = 0;
  std::array<std::size_t, capacity::kMaxGestures> offset_{};  // first threshold state of each model
  std::size_t total_states_ = 0;
  std::array<double, capacity::kMaxThresholdStates> self_{};  // self-transition of each state
  EmissionTable emissions_;  // every state's log emission, with its constants computed once
  using StateRow = std::array<double, capacity::kMaxThresholdStates>;
  // Per frame of the window: exp(log b - model shift) for every state of every model (1 for a missing
  // frame), the model shifts, the same rescaled to the frame's common shift for the threshold model.
  std::array<StateRow, capacity::kMaxWindowFrames> emission_{};
  std::array<std::array<double, capacity::kMaxGestures>, capacity::kMaxWindowFrames> shift_{};
  std::array<StateRow, capacity::kMaxWindowFrames> threshold_emission_{};
  std::array<double, capacity::kMaxWindowFrames> threshold_shift_{};
  std::array<bool, capacity::kMaxWindowFrames> missing_{};
  std::size_t head_ = 0;    // where the next frame goes
  std::size_t oldest_ = 0;  // the oldest frame of a full window
  std::size_t filled_ = 0;  // frames in the window
  double threshold_bias_ = 0;
  double temperature_ = 0;
  Recognition result_{};
};

}  // namespace taskrec::actions

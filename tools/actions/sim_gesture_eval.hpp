#pragma once
// The simulated-user protocol of taskrec-train-gestures --sim (docs/actions.md): users from
// tools/actions/sim_users.hpp, the first `train_users` for training, the others held out.
//   1. segmented: one HMM per gesture (k-means + Baum-Welch) on the training users' repetitions; every
//      held-out repetition classified by the highest whole-instance likelihood (final-state end rule);
//   2. threshold calibration: the per-frame bias of the threshold model that best separates, on the
//      training users, their repetitions (must pass) from non-gestures (must be rejected): the second half
//      of one repetition followed by the first half of a repetition of another gesture, in feature space;
//      the pass and rejection rates are then measured on the held-out users, with and without the bias;
//   3. soft evidence: the temperature (nats per frame) that minimises the negative log-likelihood of the
//      true label of the training repetitions; reported on the held-out ones (NLL, expected calibration
//      error over 10 confidence bins);
//   4. spotting: each held-out user performs the repetitions again as one continuous stream (another seed)
//      with idle rests between gestures; the runtime pipeline (algo/actions/gesture_pipeline.hpp, through
//      firmware_like/actions/gesture_stage.hpp) spots the seven non-rest gestures; a detection is right when
//      it has the true label and its [start, end] overlaps the true gesture, each truth matched once.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/actions/train.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "tools/actions/sim_users.hpp"

namespace taskrec::tools {

struct SimEvalOptions {
  std::size_t users = 8;
  std::size_t train_users = 5;
  std::size_t repetitions = 10;  // the paper recorded 5; 10 give the models every object several times
  std::uint64_t seed = 2026;
  std::size_t idle_min = 15, idle_max = 45;  // frames of idle rest between two gestures of a stream
  actions::TrainingOptions training = [] {
    actions::TrainingOptions o;
    o.states = 8;  // 12 spotted better on seeds 2026, 1-3 but worse on 10-12 (docs/actions.md)
    // Four Gaussians per state hold the users' styles and reach geometries (near and far objects, bent and
    // straight arms): segmented 92.7 -> 95.8 %, spotting F1 0.873 -> 0.920 over seven seeds (docs/actions.md).
    o.mixtures = 4;
    o.variance_floor = 0.1;  // of each feature's variance (training runs on standardised features)
    return o;
  }();
  actions::GesturePipelineOptions runtime = [] {
    actions::GesturePipelineOptions o;
    o.window = 45;
    o.smoothing = 5;
    return o;
  }();
  bool spotting = true;
  // States of the rest model: rest is stillness in any posture, with no order in time, which a long
  // left-to-right chain would cut into arbitrary pieces.
  std::size_t rest_states = 4;
  float noise_sigma_m = 0.012f;       // SimUser::noise_sigma_m of every user
  float dropout_per_frame = 0.004f;   // SimUser::dropout_per_frame of every user
  // Each training user also performs the repetitions noise-free (no dropouts): the models are trained for
  // both the Kinect's noisy joints and the simulator's clean ones. The held-out users stay noisy.
  bool train_clean = true;
};

struct RateCount {
  std::size_t hits = 0, total = 0;
  double rate() const { return total ? static_cast<double>(hits) / static_cast<double>(total) : 0; }
};

struct SpotCounts {
  std::size_t true_gestures = 0, detections = 0, matched = 0;
  // The unmatched detections: on a gesture already found (a second report of one execution), on other
  // gestures only (a wrong label), on rest only (a false alarm).
  std::size_t duplicates = 0, wrong_label = 0, false_alarms = 0;
  double start_offset_sum = 0, end_offset_sum = 0;  // detection - truth, frames, over the matched
  double precision() const { return detections ? static_cast<double>(matched) / static_cast<double>(detections) : 0; }
  double recall() const { return true_gestures ? static_cast<double>(matched) / static_cast<double>(true_gestures) : 0; }
  double f1() const {
    const double p = precision(), r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0;
  }
  double mean_start_offset() const { return matched ? start_offset_sum / static_cast<double>(matched) : 0; }
  double mean_end_offset() const { return matched ? end_offset_sum / static_cast<double>(matched) : 0; }
};

struct SimEvalResult {
  std::size_t users = 0, train_users = 0, repetitions = 0;
  std::size_t train_instances = 0;
  // Segmented, held-out users: confusion[true][predicted] over the eight gestures.
  RateCount segmented;
  std::vector<std::vector<int>> confusion;
  // Threshold model, held out: true repetitions that pass it, non-gestures it rejects; raw = bias 0.
  double threshold_bias = 0;
  RateCount gestures_pass, non_gestures_rejected, gestures_pass_raw, non_gestures_rejected_raw;
  // Soft evidence on the held-out repetitions at the chosen temperature (and at 0: the exact posterior).
  double temperature = 0;
  double nll = 0, nll_exact = 0;      // mean -log p(true gesture)
  double ece = 0, ece_exact = 0;      // expected calibration error, 10 bins of the top probability
  double mean_confidence = 0;         // mean top probability
  // Spotting on the held-out users' continuous streams (the seven gestures other than rest), with the
  // filler bias chosen on the training users' streams (and the F1 it had there).
  SpotCounts spotting;
  // Per frame of the held-out streams (frames with a recognition): the top gesture of the window's n-best
  // and of the network's equals the frame's true gesture; the mean p of the true gesture.
  RateCount window_frames, network_frames;
  double window_p_true = 0, network_p_true = 0;
  double spot_bias = 0, spot_penalty = 0, spot_train_f1 = 0;
  std::size_t stream_frames = 0;
  // What taskrec-train-gestures writes to config/gestures.yaml.
  io::GestureConfig config;
};

// Throws std::runtime_error when a model cannot be trained or the options are inconsistent.
SimEvalResult evaluate_sim(const SimEvalOptions& options);

// Matches the events of one stream against its steps that are counted repetitions (`instance`) of a
// gesture other than rest: right when the label is the same and [start, end] overlaps the step; each step
// matched once; the unmatched events counted as repeated, wrong label or on rest.
void score_spotting(const std::vector<SimStep>& steps, const std::vector<actions::GestureEvent>& events,
                    SpotCounts& counts);

}  // namespace taskrec::tools

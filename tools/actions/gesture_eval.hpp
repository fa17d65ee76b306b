#pragma once
// Train and test gesture HMMs on MSRC-12 by a protocol (docs/actions.md):
// - leave-one-subject-out: for each subject, train on all the others and test on it; the settings of each
//   fold (states, mixtures, variance floor, smoothing) are chosen from a grid by an inner
//   leave-one-training-subject-out split of the fold's training subjects only;
// - cross-performer: the same folds with the fixed settings of the options, no inner choice;
// - leave-one-out: each instance tested by models trained on all the others (fixed settings).
// Instances are classified as the gesture whose HMM gives the highest likelihood of the whole segmented
// instance (the path ends in the model's last state).
#include <cstddef>
#include <string>
#include <vector>

#include "algo/actions/train.hpp"
#include "tools/actions/msrc12.hpp"

namespace taskrec::tools {

// The fixed settings of cross-performer and leave-one-out: 8 states, variance floor 0.05 (docs/actions.md
// tells how they were chosen: on the test figure of two subjects).
inline actions::TrainingOptions msrc12_training() {
  actions::TrainingOptions o;
  o.states = 8;
  o.variance_floor = 0.05;
  return o;
}

// What the inner split chooses, per fold.
struct GestureSettings {
  std::size_t states = 8;
  std::size_t mixtures = 1;
  double variance_floor = 0.05;
  // The floor is relative to each feature's spread over the training instances (training on standardised
  // features, actions::FeatureScaling), not in the features' own units.
  bool relative_floor = false;
  std::size_t smoothing = 1;  // frames of the joints' moving average before the features, [1, 8]
};

// The candidates of the inner choice: every combination, in this order (states slowest, smoothing fastest),
// the first of equal inner accuracy kept, so the smaller settings win a tie.
struct SettingsGrid {
  std::vector<std::size_t> states{8, 12, 16};
  std::vector<std::size_t> mixtures{1, 2};
  std::vector<double> variance_floor{0.1, 0.2, 0.3, 0.5};
  bool relative_floor = true;  // of every candidate
  std::vector<std::size_t> smoothing{1};
};
std::vector<GestureSettings> grid_candidates(const SettingsGrid& grid);

struct GestureEvalOptions {
  std::string protocol = "leave-one-subject-out";  // or "cross-performer", "leave-one-out"
  actions::TrainingOptions training = msrc12_training();  // iterations; states, mixtures, floor when fixed
  SettingsGrid grid;  // leave-one-subject-out only
  std::size_t before = 30;  // segmentation: frames before the action point
  std::size_t after = 30;   // and after it
  bool count_rejections = true;  // also run the sliding-window recogniser with its threshold model
  bool relative_floor = false;  // fixed settings: the floor relative to each feature's spread
  std::size_t smoothing = 1;    // fixed settings: frames of the joints' moving average, [1, 8]
  // evaluate_msrc12 only: each subject's features standardised by that subject's own centre and spread over
  // all its instances (unlabelled, the test subject's included: transductive). The models are then over
  // normalised features, which neither the runtime nor the model file knows of.
  bool normalise_per_subject = false;
};

// One outer fold of leave-one-subject-out: `test` is tested by models trained on `train` (every other
// subject, ascending).
struct SubjectFold {
  int test = 0;
  std::vector<int> train;
};
// One fold per distinct subject, in ascending order of the test subject.
std::vector<SubjectFold> subject_folds(const std::vector<int>& subjects);

struct FoldReport {
  int subject = 0;                 // the test subject
  std::vector<int> train;          // the subjects the fold's models are trained on
  std::size_t instances = 0, correct = 0;
  GestureSettings settings;        // chosen by the inner split (or the fixed ones)
  double inner_accuracy = -1;      // of the chosen settings on the inner split; -1 when fixed
  // The subjects whose instances the inner choice trained or scored on (never `subject`).
  std::vector<int> selection_subjects;
  double accuracy() const { return instances ? static_cast<double>(correct) / static_cast<double>(instances) : 0; }
};

struct GestureEvalResult {
  std::string protocol;
  std::vector<int> gestures;                 // the gesture ids, in the order of the confusion matrix
  std::size_t instances = 0;
  std::size_t correct = 0;
  std::vector<std::vector<int>> confusion;   // [true][predicted]
  std::size_t unclassified = 0;              // no model explained the instance (counted as wrong)
  // Instances the sliding-window recogniser (window = the instance) gives to the threshold model: true
  // gestures rejected as no gesture. Not part of the accuracy, which compares the gesture models only.
  std::size_t rejected = 0;
  std::vector<FoldReport> folds;             // subject folds (leave-one-subject-out, cross-performer)
  std::size_t candidates = 0;                // settings tried by each inner choice
  double accuracy() const { return instances ? static_cast<double>(correct) / static_cast<double>(instances) : 0; }
};

// Throws std::runtime_error for an unknown protocol, too few subjects (two for cross-performer, three for
// leave-one-subject-out), an empty grid, or a training failure (with the gesture it concerns).
GestureEvalResult evaluate_msrc12(const std::vector<Msrc12Sequence>& sequences, const GestureEvalOptions& options);

// Models of every gesture of the sequences, trained on all their subjects with the settings chosen by
// leave-one-subject-out over those subjects (the inner procedure of evaluate_msrc12 over all the data).
struct Msrc12Models {
  std::vector<int> gestures;                 // ascending; models[k] is the model of gestures[k]
  std::vector<actions::GaussianHmm> models;
  std::vector<int> subjects;
  std::size_t instances = 0;
  GestureSettings settings;
  double inner_accuracy = 0;
  std::size_t candidates = 0;
};
// Throws std::runtime_error with fewer than two subjects or a training failure.
Msrc12Models train_msrc12_models(const std::vector<Msrc12Sequence>& sequences, const GestureEvalOptions& options);

// Scores given models (models[k] is gesture gestures[k]) on the segmented instances of the sequences, the
// features smoothed over `smoothing` frames. Throws std::runtime_error when a gesture of the data has no model.
GestureEvalResult score_msrc12(const std::vector<int>& gestures, const std::vector<actions::GaussianHmm>& models,
                               std::size_t smoothing, const std::vector<Msrc12Sequence>& sequences,
                               std::size_t before, std::size_t after);

}  // namespace taskrec::tools

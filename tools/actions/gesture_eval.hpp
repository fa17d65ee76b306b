#pragma once
// Train and test gesture HMMs on MSRC-12 by a protocol: cross-performer (train on every other performer,
// test on one, for each performer) or leave-one-out (each instance tested by models trained on all the
// others). Instances are classified as the gesture whose HMM gives the highest likelihood of the whole
// segmented instance (the path ends in the model's last state).
#include <cstddef>
#include <string>
#include <vector>

#include "algo/actions/train.hpp"
#include "tools/actions/msrc12.hpp"

namespace taskrec::tools {

// The settings used for MSRC-12 (docs/actions.md): 8 states, variance floor 0.05. Chosen by looking at
// cross-performer accuracy on this same data (no separate validation set): the figures are optimistic.
inline actions::TrainingOptions msrc12_training() {
  actions::TrainingOptions o;
  o.states = 8;
  o.variance_floor = 0.05;
  return o;
}

struct GestureEvalOptions {
  std::string protocol = "cross-performer";  // or "leave-one-out"
  actions::TrainingOptions training = msrc12_training();
  std::size_t before = 30;  // segmentation: frames before the action point
  std::size_t after = 30;   // and after it
  bool count_rejections = true;  // also run the sliding-window recogniser with its threshold model
  // Train on standardised features (actions::FeatureScaling of the fold's training instances): the
  // variance floor is then relative to each feature's spread.
  bool relative_floor = false;
  std::size_t smoothing = 1;  // frames of the joints' moving average before the features, [1, 8]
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
  double accuracy() const { return instances ? static_cast<double>(correct) / static_cast<double>(instances) : 0; }
};

// Throws std::runtime_error for an unknown protocol, a single performer under cross-performer, or a training
// failure (with the gesture it concerns).
GestureEvalResult evaluate_msrc12(const std::vector<Msrc12Sequence>& sequences, const GestureEvalOptions& options);

}  // namespace taskrec::tools

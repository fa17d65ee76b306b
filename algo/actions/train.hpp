#pragma once
// Training of one gesture HMM from example sequences: k-means initialisation, then Baum-Welch (EM) for a
// left-to-right model with diagonal-Gaussian emissions. Load-time code: it allocates (std::vector), never
// in a per-frame call; no exceptions.
//
// Initialisation: each sequence is cut into `states` equal parts in time; the mean of part k over all
// sequences seeds centroid k, and Lloyd's k-means then moves the centroids over all frames. Centroid k
// becomes state k's mean (so the states keep the order of the gesture in time), its cluster's spread the
// variance, and the self-transition 1 - states / (mean sequence length). With several components per state,
// each state's frames are split by k-means again (seeded by equal parts along the feature in which they
// spread most, relative to its global variance): component m takes its sub-cluster's mean and spread, and
// the weight (frames + 1) / (state frames + mixtures).
#include <array>
#include <cstddef>
#include <vector>

#include "algo/actions/hmm.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

// One example: `frames` rows of `dims` values, row-major.
struct FeatureSequence {
  std::vector<double> values;
  std::size_t frames = 0;
};

struct TrainingOptions {
  std::size_t states = 6;           // [1, kMaxHmmStates]
  std::size_t mixtures = 1;         // Gaussian components per state, [1, kMaxMixtures]
  std::size_t kmeans_iterations = 10;
  std::size_t max_iterations = 30;  // Baum-Welch iterations at most
  double tolerance = 1e-4;          // stop when the mean log-likelihood per frame gains less than this
  double variance_floor = 1e-4;     // every variance is at least this
  EndRule end = EndRule::kFinalState;
};

struct TrainingReport {
  std::vector<double> log_likelihood;  // total over the sequences: after initialisation, then each iteration
  std::size_t iterations = 0;
  std::size_t left_out = 0;  // sequences the last iteration left out (see baum_welch_step)
};

// kInvalidArgument: no sequence, a sequence shorter than `states` frames, dims out of range, a non-finite value.
Status kmeans_initialise(const std::vector<FeatureSequence>& sequences, std::size_t dims,
                         const TrainingOptions& options, GaussianHmm& out);

// One Baum-Welch re-estimation of `hmm` from the sequences; `log_likelihood` gets the total before it. A
// sequence the model gives probability zero in double precision (no path ends in the last state, or the
// emissions underflow) is left out of this iteration and counted in `skipped`; kInconsistent when all are.
Status baum_welch_step(const std::vector<FeatureSequence>& sequences, const TrainingOptions& options,
                       GaussianHmm& hmm, double& log_likelihood, std::size_t* skipped = nullptr);

// Per-feature centre (mean) and spread (standard deviation) over every frame of a training set. Training
// on standardised features makes the variance floor relative to each feature's spread; the trained model
// is mapped back to the raw features (mean * spread + centre, variance * spread^2), which changes the
// likelihood of every model by the same constant, so the runtime needs no normalisation.
struct FeatureScaling {
  std::array<double, capacity::kMaxFeatureDims> centre{}, spread{};
};
FeatureScaling feature_scaling(const std::vector<FeatureSequence>& sequences, std::size_t dims);
void standardise(std::vector<FeatureSequence>& sequences, const FeatureScaling& scaling, std::size_t dims);
void unstandardise(GaussianHmm& hmm, const FeatureScaling& scaling);

// Initialisation and Baum-Welch until it converges.
Status train_gesture_hmm(const std::vector<FeatureSequence>& sequences, std::size_t dims,
                         const TrainingOptions& options, GaussianHmm& out, TrainingReport* report = nullptr);

}  // namespace taskrec::actions

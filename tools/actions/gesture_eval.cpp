#include "tools/actions/gesture_eval.hpp"

#include "algo/actions/recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

namespace taskrec::tools {
namespace {

using actions::FeatureSequence;
using actions::GaussianHmm;

actions::GaussianHmm train_one(std::vector<FeatureSequence> data, const actions::TrainingOptions& o, int gesture,
                               const actions::FeatureScaling* scaling) {
  GaussianHmm h;
  if (scaling != nullptr) actions::standardise(data, *scaling, actions::kMotionFeatures);
  const Status s = actions::train_gesture_hmm(data, actions::kMotionFeatures, o, h);
  if (s != Status::kOk) {
    throw std::runtime_error(std::string("training the model of gesture G").append(std::to_string(gesture))
                                 .append(" failed: ").append(to_string(s)));
  }
  if (scaling != nullptr) actions::unstandardise(h, *scaling);
  return h;
}

int classify(const std::vector<GaussianHmm>& models, const FeatureSequence& x) {
  int best = -1;
  double best_ll = -INFINITY;
  for (std::size_t g = 0; g < models.size(); ++g) {
    const double ll = actions::log_likelihood(models[g], x.values.data(), actions::kMotionFeatures, x.frames,
                                              actions::EndRule::kFinalState);
    if (ll > best_ll) {
      best_ll = ll;
      best = static_cast<int>(g);
    }
  }
  return best;
}

// Whether the sliding-window recogniser, its window set to the instance (at most kMaxWindowFrames, the last
// frames), gives the instance to the threshold model: a true gesture rejected as no gesture.
bool rejected(actions::GestureRecognizer& recognizer, const std::vector<GaussianHmm>& models,
              const FeatureSequence& x) {
  const std::size_t window = std::min(x.frames, capacity::kMaxWindowFrames);
  if (window == 0 || recognizer.configure(models.data(), models.size(), window) != Status::kOk) return false;
  actions::MotionFeatures f;
  f.status = actions::FeatureStatus::kOk;
  for (std::size_t t = x.frames - window; t < x.frames; ++t) {
    std::copy_n(&x.values[t * actions::kMotionFeatures], actions::kMotionFeatures, f.value.begin());
    recognizer.push(f);
  }
  return recognizer.last().state == actions::RecognitionState::kRejected;
}

}  // namespace

GestureEvalResult evaluate_msrc12(const std::vector<Msrc12Sequence>& sequences, const GestureEvalOptions& options) {
  if (options.protocol != "cross-performer" && options.protocol != "leave-one-out") {
    throw std::runtime_error(std::string("unknown protocol `").append(options.protocol)
                                 .append("` (cross-performer or leave-one-out)"));
  }
  const std::vector<GestureInstance> instances = segment_instances(sequences, options.before, options.after);
  std::vector<FeatureSequence> x;
  std::set<int> gesture_set, performer_set;
  for (const auto& in : instances) {
    const InstanceFeatures f = instance_features(sequences[in.sequence], in.begin, in.end, options.smoothing);
    x.push_back({f.values, f.frames});
    gesture_set.insert(in.gesture);
    performer_set.insert(in.performer);
  }
  GestureEvalResult r;
  r.protocol = options.protocol;
  r.gestures.assign(gesture_set.begin(), gesture_set.end());
  std::map<int, std::size_t> column;
  for (std::size_t k = 0; k < r.gestures.size(); ++k) column[r.gestures[k]] = k;
  r.confusion.assign(r.gestures.size(), std::vector<int>(r.gestures.size(), 0));
  const std::size_t min_frames = options.training.states;

  auto training_set = [&](int gesture, auto&& keep) {
    std::vector<FeatureSequence> data;
    for (std::size_t i = 0; i < instances.size(); ++i) {
      if (instances[i].gesture == gesture && x[i].frames >= min_frames && keep(i)) data.push_back(x[i]);
    }
    return data;
  };
  auto recognizer = std::make_unique<actions::GestureRecognizer>();
  auto record = [&](std::size_t i, int predicted, const std::vector<GaussianHmm>& models) {
    ++r.instances;
    if (options.count_rejections && x[i].frames > 0 && rejected(*recognizer, models, x[i])) ++r.rejected;
    const std::size_t t = column[instances[i].gesture];
    if (predicted < 0) {
      ++r.unclassified;
      return;
    }
    ++r.confusion[t][static_cast<std::size_t>(predicted)];
    if (static_cast<std::size_t>(predicted) == t) ++r.correct;
  };

  if (options.protocol == "cross-performer") {
    if (performer_set.size() < 2) throw std::runtime_error("cross-performer needs at least two performers");
    for (int p : performer_set) {
      std::vector<FeatureSequence> fold;
      for (std::size_t i = 0; i < instances.size(); ++i) {
        if (instances[i].performer != p) fold.push_back(x[i]);
      }
      const actions::FeatureScaling scaling = actions::feature_scaling(fold, actions::kMotionFeatures);
      const actions::FeatureScaling* scale = options.relative_floor ? &scaling : nullptr;
      std::vector<GaussianHmm> models;
      for (int g : r.gestures) {
        models.push_back(train_one(training_set(g, [&](std::size_t i) { return instances[i].performer != p; }),
                                   options.training, g, scale));
      }
      for (std::size_t i = 0; i < instances.size(); ++i) {
        if (instances[i].performer != p) continue;
        record(i, x[i].frames > 0 ? classify(models, x[i]) : -1, models);
      }
    }
  } else {
    // The models of the other gestures do not depend on the held-out instance: only its own gesture's model
    // is retrained without it, which is exactly leave-one-out (training is deterministic).
    // The spread of each feature is taken over all instances, the held-out one included (1/240 of the
    // frames, no labels): one scaling keeps the other gestures' models exactly those of leave-one-out.
    const actions::FeatureScaling scaling = actions::feature_scaling(x, actions::kMotionFeatures);
    const actions::FeatureScaling* scale = options.relative_floor ? &scaling : nullptr;
    std::vector<GaussianHmm> full;
    for (int g : r.gestures) {
      full.push_back(train_one(training_set(g, [](std::size_t) { return true; }), options.training, g, scale));
    }
    for (std::size_t i = 0; i < instances.size(); ++i) {
      std::vector<GaussianHmm> models = full;
      const std::size_t t = column[instances[i].gesture];
      models[t] = train_one(training_set(instances[i].gesture, [&](std::size_t k) { return k != i; }),
                            options.training, instances[i].gesture, scale);
      record(i, x[i].frames > 0 ? classify(models, x[i]) : -1, models);
    }
  }
  return r;
}

}  // namespace taskrec::tools

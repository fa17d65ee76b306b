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

// The segmented instances of a set of sequences and their features, computed once per smoothing.
class Corpus {
 public:
  Corpus(const std::vector<Msrc12Sequence>& sequences, std::size_t before, std::size_t after,
         bool per_subject = false)
      : instances(segment_instances(sequences, before, after)), sequences_(sequences), per_subject_(per_subject) {
    std::set<int> g, p;
    for (const auto& in : instances) {
      g.insert(in.gesture);
      p.insert(in.performer);
    }
    gestures.assign(g.begin(), g.end());
    subjects.assign(p.begin(), p.end());
  }
  const std::vector<FeatureSequence>& features(std::size_t smoothing) {
    auto it = x_.find(smoothing);
    if (it != x_.end()) return it->second;
    std::vector<FeatureSequence>& x = x_[smoothing];
    for (const auto& in : instances) {
      InstanceFeatures f = instance_features(sequences_[in.sequence], in.begin, in.end, smoothing);
      x.push_back({std::move(f.values), f.frames});
    }
    if (per_subject_) standardise_per_subject(x);
    return x;
  }

  const std::vector<GestureInstance> instances;
  std::vector<int> gestures, subjects;  // ascending

 private:
  // Each subject's features standardised by that subject's own centre and spread over all its frames.
  void standardise_per_subject(std::vector<FeatureSequence>& x) const {
    for (int p : subjects) {
      std::vector<FeatureSequence> mine;
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (instances[i].performer == p) mine.push_back(std::move(x[i]));
      }
      actions::standardise(mine, actions::feature_scaling(mine, actions::kMotionFeatures), actions::kMotionFeatures);
      std::size_t k = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (instances[i].performer == p) x[i] = std::move(mine[k++]);
      }
    }
  }

  const std::vector<Msrc12Sequence>& sequences_;
  bool per_subject_;
  std::map<std::size_t, std::vector<FeatureSequence>> x_;
};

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

actions::TrainingOptions training_of(const GestureSettings& s, const GestureEvalOptions& options) {
  actions::TrainingOptions t = options.training;
  t.states = s.states;
  t.mixtures = s.mixtures;
  t.variance_floor = s.variance_floor;
  return t;
}

GestureSettings fixed_settings(const GestureEvalOptions& options) {
  return {options.training.states, options.training.mixtures, options.training.variance_floor, options.relative_floor,
          options.smoothing};
}

// One model per gesture of the corpus (in its order), trained on the instances `keep(i)` accepts.
template <class Keep>
std::vector<GaussianHmm> train_models(Corpus& corpus, const GestureSettings& s, const GestureEvalOptions& options,
                                      Keep&& keep) {
  const std::vector<FeatureSequence>& x = corpus.features(s.smoothing);
  std::vector<bool> kept(x.size());
  std::vector<FeatureSequence> all;
  for (std::size_t i = 0; i < x.size(); ++i) {
    kept[i] = keep(i);
    if (kept[i] && s.relative_floor) all.push_back(x[i]);
  }
  const actions::FeatureScaling scaling = actions::feature_scaling(all, actions::kMotionFeatures);
  const actions::TrainingOptions t = training_of(s, options);
  std::vector<GaussianHmm> models;
  for (int g : corpus.gestures) {
    std::vector<FeatureSequence> data;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (kept[i] && corpus.instances[i].gesture == g && x[i].frames >= s.states) data.push_back(x[i]);
    }
    models.push_back(train_one(std::move(data), t, g, s.relative_floor ? &scaling : nullptr));
  }
  return models;
}

// The index of the model of highest likelihood of the whole instance; -1 when none explains it.
int classify(const std::vector<GaussianHmm>& models, const FeatureSequence& x) {
  if (x.frames == 0) return -1;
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

// Accumulates the classifications of instances into a result whose confusion matrix is over `gestures`.
class Scorer {
 public:
  Scorer(GestureEvalResult& r, const std::vector<int>& gestures, bool count_rejections)
      : r_(r), count_rejections_(count_rejections), recognizer_(std::make_unique<actions::GestureRecognizer>()) {
    r_.gestures = gestures;
    for (std::size_t k = 0; k < gestures.size(); ++k) column_[gestures[k]] = k;
    r_.confusion.assign(gestures.size(), std::vector<int>(gestures.size(), 0));
  }
  // Scores one instance of gesture `truth`; true when it is classified right.
  bool record(int truth, const FeatureSequence& x, const std::vector<GaussianHmm>& models) {
    const int predicted = classify(models, x);
    ++r_.instances;
    if (count_rejections_ && x.frames > 0 && rejected(*recognizer_, models, x)) ++r_.rejected;
    const std::size_t t = column_.at(truth);
    if (predicted < 0) {
      ++r_.unclassified;
      return false;
    }
    ++r_.confusion[t][static_cast<std::size_t>(predicted)];
    if (static_cast<std::size_t>(predicted) != t) return false;
    ++r_.correct;
    return true;
  }

 private:
  GestureEvalResult& r_;
  bool count_rejections_;
  std::map<int, std::size_t> column_;
  std::unique_ptr<actions::GestureRecognizer> recognizer_;
};

struct Choice {
  GestureSettings settings;
  double accuracy = -1;
  std::set<int> seen;  // subjects whose instances were trained or scored on
};

// The candidate of highest accuracy on leave-one-subject-out over `subjects` (pooled over their instances),
// the first of equal accuracy kept. Only the instances of `subjects` are touched.
Choice choose_settings(Corpus& corpus, const std::vector<int>& subjects, const std::vector<GestureSettings>& candidates,
                       const GestureEvalOptions& options) {
  if (subjects.size() < 2) throw std::runtime_error("choosing settings needs at least two training subjects");
  Choice best;
  for (const GestureSettings& c : candidates) {
    std::size_t correct = 0, n = 0;
    std::set<int> seen;
    for (const SubjectFold& inner : subject_folds(subjects)) {
      const std::vector<GaussianHmm> models = train_models(corpus, c, options, [&](std::size_t i) {
        const int p = corpus.instances[i].performer;
        const bool keep = std::find(inner.train.begin(), inner.train.end(), p) != inner.train.end();
        if (keep) seen.insert(p);
        return keep;
      });
      const std::vector<FeatureSequence>& x = corpus.features(c.smoothing);
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (corpus.instances[i].performer != inner.test) continue;
        seen.insert(inner.test);
        ++n;
        const int k = classify(models, x[i]);
        if (k >= 0 && corpus.gestures[static_cast<std::size_t>(k)] == corpus.instances[i].gesture) ++correct;
      }
    }
    const double accuracy = n ? static_cast<double>(correct) / static_cast<double>(n) : 0;
    if (accuracy > best.accuracy) best = {c, accuracy, seen};
  }
  return best;
}

}  // namespace

std::vector<GestureSettings> grid_candidates(const SettingsGrid& grid) {
  std::vector<GestureSettings> out;
  for (std::size_t s : grid.states) {
    for (std::size_t m : grid.mixtures) {
      for (double f : grid.variance_floor) {
        for (std::size_t k : grid.smoothing) out.push_back({s, m, f, grid.relative_floor, k});
      }
    }
  }
  return out;
}

std::vector<SubjectFold> subject_folds(const std::vector<int>& subjects) {
  std::vector<int> s = subjects;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  std::vector<SubjectFold> out;
  for (int test : s) {
    SubjectFold f;
    f.test = test;
    for (int other : s) {
      if (other != test) f.train.push_back(other);
    }
    out.push_back(std::move(f));
  }
  return out;
}

GestureEvalResult evaluate_msrc12(const std::vector<Msrc12Sequence>& sequences, const GestureEvalOptions& options) {
  const bool loso = options.protocol == "leave-one-subject-out";
  if (!loso && options.protocol != "cross-performer" && options.protocol != "leave-one-out") {
    throw std::runtime_error(std::string("unknown protocol `").append(options.protocol)
                                 .append("` (leave-one-subject-out, cross-performer or leave-one-out)"));
  }
  Corpus corpus(sequences, options.before, options.after, options.normalise_per_subject);
  GestureEvalResult r;
  r.protocol = options.protocol;
  Scorer scorer(r, corpus.gestures, options.count_rejections);

  if (options.protocol == "leave-one-out") {
    // The models of the other gestures do not depend on the held-out instance: only its own gesture's model
    // is retrained without it, which is exactly leave-one-out (training is deterministic).
    // The spread of each feature is taken over all instances, the held-out one included (1/486 of the
    // frames, no labels): one scaling keeps the other gestures' models exactly those of leave-one-out.
    const GestureSettings s = fixed_settings(options);
    const std::vector<FeatureSequence>& x = corpus.features(s.smoothing);
    const actions::FeatureScaling scaling = actions::feature_scaling(x, actions::kMotionFeatures);
    const actions::FeatureScaling* scale = s.relative_floor ? &scaling : nullptr;
    const actions::TrainingOptions t = training_of(s, options);
    auto training_set = [&](int gesture, std::size_t left_out) {
      std::vector<FeatureSequence> data;
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (corpus.instances[i].gesture == gesture && x[i].frames >= s.states && i != left_out) data.push_back(x[i]);
      }
      return data;
    };
    std::vector<GaussianHmm> full;
    for (int g : corpus.gestures) full.push_back(train_one(training_set(g, x.size()), t, g, scale));
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::vector<GaussianHmm> models = full;
      const int g = corpus.instances[i].gesture;
      const auto k = static_cast<std::size_t>(std::find(corpus.gestures.begin(), corpus.gestures.end(), g) -
                                              corpus.gestures.begin());
      models[k] = train_one(training_set(g, i), t, g, scale);
      scorer.record(g, x[i], models);
    }
    return r;
  }

  if (corpus.subjects.size() < (loso ? 3u : 2u)) {
    throw std::runtime_error(options.protocol + " needs at least " + (loso ? "three" : "two") + " subjects, found " +
                             std::to_string(corpus.subjects.size()));
  }
  const std::vector<GestureSettings> candidates = grid_candidates(options.grid);
  if (loso && candidates.empty()) throw std::runtime_error("the settings grid is empty");
  r.candidates = loso ? candidates.size() : 1;
  for (const SubjectFold& fold : subject_folds(corpus.subjects)) {
    FoldReport rep;
    rep.subject = fold.test;
    rep.train = fold.train;
    rep.settings = fixed_settings(options);
    if (loso) {
      // The inner choice sees the training subjects only: the test subject's instances are not passed on.
      const Choice c = choose_settings(corpus, fold.train, candidates, options);
      rep.settings = c.settings;
      rep.inner_accuracy = c.accuracy;
      rep.selection_subjects.assign(c.seen.begin(), c.seen.end());
    }
    const std::vector<GaussianHmm> models = train_models(
        corpus, rep.settings, options, [&](std::size_t i) { return corpus.instances[i].performer != fold.test; });
    const std::vector<FeatureSequence>& x = corpus.features(rep.settings.smoothing);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (corpus.instances[i].performer != fold.test) continue;
      ++rep.instances;
      if (scorer.record(corpus.instances[i].gesture, x[i], models)) ++rep.correct;
    }
    r.folds.push_back(std::move(rep));
  }
  return r;
}

Msrc12Models train_msrc12_models(const std::vector<Msrc12Sequence>& sequences, const GestureEvalOptions& options) {
  Corpus corpus(sequences, options.before, options.after);
  if (corpus.subjects.size() < 2) {
    throw std::runtime_error("choosing the settings needs at least two subjects, found " +
                             std::to_string(corpus.subjects.size()));
  }
  const std::vector<GestureSettings> candidates = grid_candidates(options.grid);
  if (candidates.empty()) throw std::runtime_error("the settings grid is empty");
  const Choice c = choose_settings(corpus, corpus.subjects, candidates, options);
  Msrc12Models m;
  m.gestures = corpus.gestures;
  m.subjects = corpus.subjects;
  m.instances = corpus.instances.size();
  m.settings = c.settings;
  m.inner_accuracy = c.accuracy;
  m.candidates = candidates.size();
  m.models = train_models(corpus, c.settings, options, [](std::size_t) { return true; });
  return m;
}

GestureEvalResult score_msrc12(const std::vector<int>& gestures, const std::vector<GaussianHmm>& models,
                               std::size_t smoothing, const std::vector<Msrc12Sequence>& sequences,
                               std::size_t before, std::size_t after) {
  if (gestures.size() != models.size()) throw std::runtime_error("one model per gesture is needed");
  Corpus corpus(sequences, before, after);
  for (int g : corpus.gestures) {
    if (std::find(gestures.begin(), gestures.end(), g) == gestures.end()) {
      throw std::runtime_error("the data hold gesture G" + std::to_string(g) + ", which has no model");
    }
  }
  GestureEvalResult r;
  r.protocol = "evaluate";
  Scorer scorer(r, gestures, true);
  const std::vector<FeatureSequence>& x = corpus.features(smoothing);
  for (std::size_t i = 0; i < x.size(); ++i) scorer.record(corpus.instances[i].gesture, x[i], models);
  return r;
}

}  // namespace taskrec::tools

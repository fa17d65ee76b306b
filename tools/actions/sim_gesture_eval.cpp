#include "tools/actions/sim_gesture_eval.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "algo/actions/features.hpp"
#include "algo/actions/recognizer.hpp"
#include "firmware_like/actions/gesture_stage.hpp"
#include "tools/actions/sim_users.hpp"

namespace taskrec::tools {
namespace {

using actions::FeatureSequence;
using actions::GaussianHmm;
constexpr std::size_t D = actions::kMotionFeatures;
constexpr std::size_t G = hal::kGestures;
constexpr int kRest = static_cast<int>(hal::Gesture::kRest);

struct Instance {
  int gesture = 0;
  std::size_t user = 0;
  bool idle = false;  // an idle rest between two repetitions: training data of rest, never tested
  FeatureSequence x;
};

// The features the runtime computes (GesturePipeline: smoothing, then the feature stream).
std::vector<actions::MotionFeatures> stream_features(const SimRecording& rec, std::size_t smoothing) {
  actions::PoseSmoother smoother;
  smoother.configure(smoothing);
  actions::MotionFeatureStream stream;
  std::vector<actions::MotionFeatures> out;
  out.reserve(rec.skeleton.size());
  for (const auto& s : rec.skeleton) out.push_back(stream.push(smoother.push(runtime::to_body_pose(s))));
  return out;
}

// The repetitions of a recording, each the features of its frames that have them.
void add_instances(const SimRecording& rec, std::size_t user, std::size_t smoothing, std::vector<Instance>& out) {
  const auto f = stream_features(rec, smoothing);
  for (const SimStep& st : rec.steps) {
    Instance in;
    in.idle = !st.instance;
    in.gesture = static_cast<int>(st.gesture);
    in.user = user;
    for (std::size_t t = st.start; t < st.start + st.frames; ++t) {
      if (!f[t].ok()) continue;
      in.x.values.insert(in.x.values.end(), f[t].value.begin(), f[t].value.begin() + D);
      ++in.x.frames;
    }
    out.push_back(std::move(in));
  }
}

int classify(const std::vector<GaussianHmm>& models, const FeatureSequence& x) {
  int best = -1;
  double best_ll = -INFINITY;
  for (std::size_t g = 0; g < models.size(); ++g) {
    const double ll = actions::log_likelihood(models[g], x.values.data(), D, x.frames, actions::EndRule::kFinalState);
    if (ll > best_ll) {
      best_ll = ll;
      best = static_cast<int>(g);
    }
  }
  return best;
}

// The sliding-window recogniser's raw scores of a sequence (window = its last min(frames, 120) frames).
struct WindowScores {
  double ll[G] = {};
  double ll_threshold = -INFINITY;
  std::size_t frames = 0;
  bool valid = false;
  double margin() const {  // (best gesture - threshold) per frame
    double m = -INFINITY;
    for (double l : ll) m = std::max(m, l);
    return (m - ll_threshold) / static_cast<double>(frames);
  }
};

WindowScores window_scores(actions::GestureRecognizer& r, const std::vector<GaussianHmm>& models,
                           const FeatureSequence& x) {
  WindowScores w;
  const std::size_t window = std::min(x.frames, capacity::kMaxWindowFrames);
  if (window == 0 || r.configure(models.data(), models.size(), window) != Status::kOk) return w;
  r.set_calibration(0, 0);
  actions::MotionFeatures f;
  f.status = actions::FeatureStatus::kOk;
  for (std::size_t t = x.frames - window; t < x.frames; ++t) {
    std::copy_n(&x.values[t * D], D, f.value.begin());
    r.push(f);
  }
  const actions::Recognition& res = r.last();
  if (res.count != models.size()) return w;
  for (std::size_t k = 0; k < res.count; ++k) w.ll[res.nbest[k].gesture] = res.nbest[k].log_likelihood;
  w.ll_threshold = res.log_likelihood_no_gesture;
  w.frames = window;
  w.valid = std::isfinite(w.ll_threshold);
  return w;
}

// Posterior of the eight gestures and "none" at temperature tau (0: exact), with the bias applied.
void posterior(const WindowScores& w, double bias, double tau, double* p) {
  const double n = static_cast<double>(w.frames);
  const double beta = tau > 0 ? 1.0 / (tau * n) : 1.0;
  double l[G + 1];
  double m = -INFINITY;
  for (std::size_t g = 0; g < G; ++g) m = std::max(m, l[g] = w.ll[g] * beta);
  m = std::max(m, l[G] = (w.ll_threshold + bias * n) * beta);
  double z = 0;
  for (std::size_t g = 0; g <= G; ++g) z += p[g] = std::exp(l[g] - m);
  for (std::size_t g = 0; g <= G; ++g) p[g] /= z;
}

struct Calibration {
  double nll = 0, ece = 0, confidence = 0;
};

Calibration calibration(const std::vector<WindowScores>& w, const std::vector<int>& truth, double bias, double tau) {
  Calibration c;
  constexpr std::size_t kBins = 10;
  double bin_conf[kBins] = {}, bin_acc[kBins] = {}, bin_n[kBins] = {};
  std::size_t n = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!w[i].valid) continue;
    double p[G + 1];
    posterior(w[i], bias, tau, p);
    c.nll -= std::log(std::max(p[truth[i]], 1e-12));
    const auto top = static_cast<std::size_t>(std::max_element(p, p + G + 1) - p);
    const std::size_t b = std::min(kBins - 1, static_cast<std::size_t>(p[top] * kBins));
    bin_conf[b] += p[top];
    bin_acc[b] += static_cast<int>(top) == truth[i] ? 1 : 0;
    bin_n[b] += 1;
    c.confidence += p[top];
    ++n;
  }
  if (n == 0) return c;
  for (std::size_t b = 0; b < kBins; ++b) c.ece += std::fabs(bin_acc[b] - bin_conf[b]);
  c.ece /= static_cast<double>(n);
  c.nll /= static_cast<double>(n);
  c.confidence /= static_cast<double>(n);
  return c;
}

// Non-gestures: the second half of one repetition followed by the first half of a repetition of another
// (non-rest) gesture of the same user, `next` repetitions later in the list.
std::vector<FeatureSequence> splices(const std::vector<Instance>& in, std::size_t user) {
  std::vector<const Instance*> mine;
  for (const auto& i : in) {
    if (i.user == user && i.gesture != kRest && i.x.frames >= 8) mine.push_back(&i);
  }
  std::vector<FeatureSequence> out;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const Instance* a = mine[k];
    for (std::size_t step = 1; step < mine.size(); ++step) {
      const Instance* b = mine[(k + step) % mine.size()];
      if (b->gesture == a->gesture) continue;
      FeatureSequence s;
      const std::size_t ha = a->x.frames / 2, hb = b->x.frames / 2;
      s.values.assign(a->x.values.begin() + static_cast<std::ptrdiff_t>(ha * D), a->x.values.end());
      s.values.insert(s.values.end(), b->x.values.begin(), b->x.values.begin() + static_cast<std::ptrdiff_t>(hb * D));
      s.frames = a->x.frames - ha + hb;
      out.push_back(std::move(s));
      break;
    }
  }
  return out;
}

// The per-frame bias (in margin units) that maximises TPR + TNR: pass iff margin > bias.
double choose_bias(std::vector<double> pos, std::vector<double> neg) {
  std::vector<double> all = pos;
  all.insert(all.end(), neg.begin(), neg.end());
  std::sort(all.begin(), all.end());
  std::sort(pos.begin(), pos.end());
  std::sort(neg.begin(), neg.end());
  double best = -1, bias = 0;
  for (std::size_t k = 0; k + 1 < all.size(); ++k) {
    const double b = 0.5 * (all[k] + all[k + 1]);
    const double tpr = static_cast<double>(pos.end() - std::upper_bound(pos.begin(), pos.end(), b)) /
                       static_cast<double>(std::max<std::size_t>(1, pos.size()));
    const double tnr = static_cast<double>(std::upper_bound(neg.begin(), neg.end(), b) - neg.begin()) /
                       static_cast<double>(std::max<std::size_t>(1, neg.size()));
    if (tpr + tnr > best) {
      best = tpr + tnr;
      bias = b;
    }
  }
  return std::clamp(bias, -50.0, 50.0);
}

// Matches the events of one stream against its non-rest repetitions: a detection is right when it has the
// true label and its [start, end] overlaps the true gesture; each truth is matched once.
}  // namespace

void score_spotting(const std::vector<SimStep>& steps, const std::vector<actions::GestureEvent>& events,
                    SpotCounts& c) {
  std::vector<const SimStep*> truth;
  for (const SimStep& st : steps) {
    if (st.instance && st.gesture != hal::Gesture::kRest) truth.push_back(&st);
  }
  std::vector<bool> used(truth.size(), false);
  c.true_gestures += truth.size();
  c.detections += events.size();
  for (const auto& e : events) {
    bool found = false, overlaps_same = false, overlaps_other = false;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const SimStep& t = *truth[k];
      const bool overlap = e.start_frame < t.start + t.frames && e.end_frame >= t.start;
      if (!overlap) continue;
      const bool same = e.gesture == static_cast<int>(t.gesture);
      overlaps_same = overlaps_same || same;
      overlaps_other = overlaps_other || !same;
      if (used[k] || !same) continue;
      used[k] = true;
      found = true;
      ++c.matched;
      c.start_offset_sum += static_cast<double>(e.start_frame) - static_cast<double>(t.start);
      c.end_offset_sum += static_cast<double>(e.end_frame) - static_cast<double>(t.start + t.frames - 1);
      break;
    }
    if (found) continue;
    if (overlaps_same) {
      ++c.duplicates;
    } else if (overlaps_other) {
      ++c.wrong_label;
    } else {
      ++c.false_alarms;
    }
  }
}

namespace {

void score_spotting(const SimRecording& rec, const std::vector<actions::GestureEvent>& events, SpotCounts& c) {
  tools::score_spotting(rec.steps, events, c);
}

}  // namespace

SimEvalResult evaluate_sim(const SimEvalOptions& o) {
  if (o.users < 2 || o.train_users < 1 || o.train_users >= o.users) {
    throw std::runtime_error("--sim needs at least one training and one held-out user (--train-users < --users)");
  }
  if (o.repetitions < 1) throw std::runtime_error("--repetitions must be at least 1");
  SimEvalResult r;
  r.users = o.users;
  r.train_users = o.train_users;
  r.repetitions = o.repetitions;
  std::vector<SimUser> users = make_sim_users(o.users, o.seed);
  for (SimUser& u : users) {
    u.noise_sigma_m = o.noise_sigma_m;
    u.dropout_per_frame = o.dropout_per_frame;
  }
  std::vector<Instance> inst;
  for (std::size_t u = 0; u < users.size(); ++u) {
    add_instances(simulate_user(users[u], o.repetitions, o.idle_min, o.idle_max), u, o.runtime.smoothing, inst);
    if (o.train_clean && u < o.train_users) {
      // The same training user again, noise-free and without dropouts (another performance): the
      // simulator's own skeleton (SimKitchen, the scenarios the loop plays) has no noise, the Kinect's
      // has about 2 cm; the models see both.
      SimUser clean = users[u];
      clean.seed ^= 0x5851f42d4c957f2dULL;
      clean.noise_sigma_m = 0;
      clean.dropout_per_frame = 0;
      add_instances(simulate_user(clean, o.repetitions, o.idle_min, o.idle_max), u, o.runtime.smoothing, inst);
    }
  }
  auto is_train = [&](const Instance& i) { return i.user < o.train_users; };

  // 1. Train, then keep the models as the file stores them (9 significant digits): every figure below is
  // of the models in config/gestures.yaml.
  // Training runs on standardised features (actions::FeatureScaling): the variance floor is relative to
  // each feature's spread over the training frames.
  std::vector<FeatureSequence> all_train;
  for (const auto& i : inst) {
    if (is_train(i)) all_train.push_back(i.x);
  }
  const actions::FeatureScaling scaling = actions::feature_scaling(all_train, D);
  all_train.clear();
  io::GestureConfig& cfg = r.config;
  for (std::size_t g = 0; g < G; ++g) {
    std::vector<FeatureSequence> data;
    for (const auto& i : inst) {
      if (is_train(i) && i.gesture == static_cast<int>(g) && i.x.frames >= o.training.states) data.push_back(i.x);
    }
    actions::standardise(data, scaling, D);
    r.train_instances += data.size();
    GaussianHmm h;
    actions::TrainingOptions training = o.training;
    if (static_cast<int>(g) == kRest) training.states = std::min(training.states, o.rest_states);
    const Status s = actions::train_gesture_hmm(data, D, training, h);
    if (s != Status::kOk) {
      throw std::runtime_error(std::string("training the model of `").append(hal::kGestureNames[g]).append("` failed: ")
                                   .append(to_string(s)));
    }
    actions::unstandardise(h, scaling);
    cfg.names.push_back(hal::kGestureNames[g]);
    cfg.models.push_back(h);
  }
  cfg.idle = hal::kGestureNames[kRest];
  cfg.options = o.runtime;
  cfg.options.spotter.idle_gesture = kRest;
  {
    io::YamlNode root;
    std::string error;
    io::GestureConfig back;
    if (!io::parse_yaml(io::gesture_config_to_yaml(cfg, ""), "(trained models)", root, error) ||
        !io::gesture_config_from_yaml(root, "(trained models)", back, error)) {
      throw std::runtime_error("the trained models do not survive their own file format: " + error);
    }
    cfg.models = back.models;
  }
  const std::vector<GaussianHmm>& models = cfg.models;

  // 1b. Segmented classification of the held-out repetitions.
  r.confusion.assign(G, std::vector<int>(G, 0));
  for (const auto& i : inst) {
    if (i.idle || is_train(i)) continue;
    ++r.segmented.total;
    const int p = i.x.frames > 0 ? classify(models, i.x) : -1;
    if (p < 0) continue;
    ++r.confusion[static_cast<std::size_t>(i.gesture)][static_cast<std::size_t>(p)];
    if (p == i.gesture) ++r.segmented.hits;
  }

  // 2. Threshold bias from the training users, rates on the held-out ones.
  auto recognizer = std::make_unique<actions::GestureRecognizer>();
  std::vector<double> pos, neg;
  std::vector<WindowScores> test_pos, test_neg, train_pos;
  std::vector<int> train_truth, test_truth;
  for (const auto& i : inst) {
    if (i.idle) continue;
    const WindowScores w = window_scores(*recognizer, models, i.x);
    if (!w.valid) continue;
    if (is_train(i)) {
      pos.push_back(w.margin());
      train_pos.push_back(w);
      train_truth.push_back(i.gesture);
    } else {
      test_pos.push_back(w);
      test_truth.push_back(i.gesture);
    }
  }
  for (std::size_t u = 0; u < users.size(); ++u) {
    for (const auto& s : splices(inst, u)) {
      const WindowScores w = window_scores(*recognizer, models, s);
      if (!w.valid) continue;
      if (u < o.train_users) {
        neg.push_back(w.margin());
      } else {
        test_neg.push_back(w);
      }
    }
  }
  r.threshold_bias = choose_bias(pos, neg);
  for (const auto& w : test_pos) {
    ++r.gestures_pass.total;
    ++r.gestures_pass_raw.total;
    r.gestures_pass.hits += w.margin() > r.threshold_bias ? 1 : 0;
    r.gestures_pass_raw.hits += w.margin() > 0 ? 1 : 0;
  }
  for (const auto& w : test_neg) {
    ++r.non_gestures_rejected.total;
    ++r.non_gestures_rejected_raw.total;
    r.non_gestures_rejected.hits += w.margin() <= r.threshold_bias ? 1 : 0;
    r.non_gestures_rejected_raw.hits += w.margin() <= 0 ? 1 : 0;
  }
  cfg.options.threshold_bias = r.threshold_bias;

  // 3. Temperature: the NLL of the true gesture over the training repetitions, on a log grid.
  double best_nll = INFINITY;
  for (int k = 0; k <= 120; ++k) {
    const double tau = std::pow(10.0, -3.0 + 5.0 * k / 120.0);  // 1e-3 .. 1e2 nats per frame
    const double nll = calibration(train_pos, train_truth, r.threshold_bias, tau).nll;
    if (nll < best_nll) {
      best_nll = nll;
      r.temperature = tau;
    }
  }
  const Calibration at = calibration(test_pos, test_truth, r.threshold_bias, r.temperature);
  const Calibration exact = calibration(test_pos, test_truth, r.threshold_bias, 0);
  r.nll = at.nll;
  r.ece = at.ece;
  r.mean_confidence = at.confidence;
  r.nll_exact = exact.nll;
  r.ece_exact = exact.ece;
  cfg.options.temperature = r.temperature;
  {
    // The temperature as the file stores it.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", r.temperature);
    cfg.options.temperature = r.temperature = std::strtod(buf, nullptr);
    std::snprintf(buf, sizeof buf, "%.9g", r.threshold_bias);
    cfg.options.threshold_bias = std::strtod(buf, nullptr);
  }

  // 4. Spotting on continuous streams: the filler's bias, then the entry penalty, chosen on the training
  // users' streams (the largest F1 over a grid, by the spotter alone on the runtime's features), then the
  // held-out users' streams through the runtime's own stage.
  if (o.spotting) {
    auto stream_of = [&](std::size_t u) {
      SimUser again = users[u];
      again.seed ^= 0x9e3779b97f4a7c15ULL;  // the same person, another performance
      return simulate_user(again, o.repetitions, o.idle_min, o.idle_max);
    };
    std::vector<SimRecording> train_streams;
    for (std::size_t u = 0; u < o.train_users; ++u) train_streams.push_back(stream_of(u));
    std::vector<std::vector<actions::MotionFeatures>> train_features;
    for (const auto& rec : train_streams) train_features.push_back(stream_features(rec, cfg.options.smoothing));
    auto spotter = std::make_unique<actions::GestureSpotter>();
    // F1 of the spotter alone on the training users' streams with these options.
    auto train_f1 = [&](const actions::SpotterOptions& so) {
      if (spotter->configure(models.data(), models.size(), so) != Status::kOk) {
        throw std::runtime_error("the spotter refused the trained models");
      }
      SpotCounts c;
      for (std::size_t u = 0; u < train_streams.size(); ++u) {
        const auto& f = train_features[u];
        std::vector<actions::GestureEvent> events;
        spotter->reset();
        actions::GestureEvent e;
        for (std::size_t t = 0; t < f.size(); ++t) {
          if (spotter->push(t, f[t], e)) events.push_back(e);
        }
        while (spotter->flush(e)) events.push_back(e);
        score_spotting(train_streams[u], events, c);
      }
      return c.f1();
    };
    actions::SpotterOptions so = cfg.options.spotter;
    so.temperature = cfg.options.temperature;
    double best_f1 = -1;
    for (int k = 0; k <= 26; ++k) {
      // Nats per frame, up to 4; ties go to the lower bias: the simulated streams hold only gestures and rest
      // (no motion for the filler to take), and on the scenario scripts (noise-free, the default person) a
      // bias above about -20 lets the filler lead through whole gestures (docs/actions.md).
      so.threshold_bias = -48.0 + 2.0 * k;
      const double f1 = train_f1(so);
      if (f1 > best_f1 + 1e-12) {
        best_f1 = f1;
        r.spot_bias = so.threshold_bias;
        r.spot_train_f1 = f1;
      }
    }
    // Then the entry (insertion) penalty at that bias, over a grid in nats; ties go to the lower penalty.
    so.threshold_bias = r.spot_bias;
    for (double penalty : {10.0, 20.0, 40.0, 80.0, 120.0, 160.0, 240.0}) {
      so.entry_penalty = penalty;
      const double f1 = train_f1(so);
      if (f1 > best_f1 + 1e-12) {
        best_f1 = f1;
        r.spot_penalty = penalty;
        r.spot_train_f1 = f1;
      }
    }
    cfg.options.spotter.entry_penalty = r.spot_penalty;
    cfg.options.spotter.threshold_bias = r.spot_bias;
    auto stage = std::make_unique<runtime::GestureStage>();
    if (stage->init(cfg) != Status::kOk) throw std::runtime_error("the gesture stage refused the trained models");
    for (std::size_t u = o.train_users; u < users.size(); ++u) {
      const SimRecording rec = stream_of(u);
      r.stream_frames += rec.skeleton.size();
      std::vector<actions::GestureEvent> events;
      stage->reset();
      for (std::size_t t = 0; t < rec.skeleton.size(); ++t) {
        const actions::GestureFrame& f = stage->push(rec.skeleton[t]);
        if (f.has_event) events.push_back(f.event);
        const int truth = static_cast<int>(rec.truth[t]);
        auto frame_score = [&](const actions::Recognition& x, RateCount& rate, double& p_true) {
          if (x.count == 0) return;
          ++rate.total;
          rate.hits += x.nbest[0].gesture == truth ? 1 : 0;
          for (std::size_t k = 0; k < x.count; ++k) p_true += x.nbest[k].gesture == truth ? x.nbest[k].p : 0.0;
        };
        frame_score(*f.recognition, r.window_frames, r.window_p_true);
        frame_score(*f.network, r.network_frames, r.network_p_true);
      }
      actions::GestureEvent last;
      while (stage->flush(last)) events.push_back(last);
      score_spotting(rec, events, r.spotting);
    }
  }
  if (r.window_frames.total) r.window_p_true /= static_cast<double>(r.window_frames.total);
  if (r.network_frames.total) r.network_p_true /= static_cast<double>(r.network_frames.total);
  return r;
}

}  // namespace taskrec::tools

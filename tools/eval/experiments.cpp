#include "tools/eval/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "tools/eval/eval.hpp"
#include "tools/eval/metrics.hpp"
#include "tools/eval/models.hpp"

namespace taskrec::eval {

namespace {

constexpr double kFloor = 1e-6;  // probabilities below this count as this in the log losses

dbn::Engine exact() { return dbn::Engine::kExact; }

std::unique_ptr<EvalModel> dbn_of(const io::ModelConfig& cfg) {
  return make_dbn(cfg, {exact(), 0.0, false, cfg.recognition.correction_floor}, "dbn_exact");
}

std::size_t argmax(std::span<const double> p) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < p.size(); ++k) best = p[k] > p[best] ? k : best;
  return best;
}

// Two inner folds of a training part: by group, or by sequence when it has fewer than two groups.
std::vector<Fold> inner_folds(const corpus::Corpus& train) {
  try {
    return folds_by_group(train, 2, false);
  } catch (const corpus::CorpusError&) {
  }
  try {
    return folds_by_group(train, 2, true);
  } catch (const corpus::CorpusError&) {
  }
  return {};
}

// The inner-CV objective of `settings`: the mean over held-out sequences of -ln p(true task) after their
// last step, plus the mean over their steps of -ln p(true next step | the person goes on).
double objective(const std::vector<Fold>& folds, const corpus::TrainSettings& settings) {
  double task_sum = 0, sequences = 0, next_sum = 0, steps = 0;
  for (const Fold& f : folds) {
    const io::ModelConfig cfg = corpus::train_model(f.train, settings);
    const std::vector<TestSequence> test = make_test_set(f.test, cfg, 0.0, 1);
    auto model = dbn_of(cfg);
    const auto nothing = static_cast<std::size_t>(cfg.model.nothing);
    for (const TestSequence& seq : test) {
      if (seq.observed.empty()) continue;
      model->reset();
      for (std::size_t t = 0; t < seq.observed.size(); ++t) {
        model->observe(seq.observed[t]);
        if (t + 1 < seq.observed.size()) {
          const auto next = model->next();
          const long truth = seq.truth[t + 1];
          const double rest = 1.0 - next[nothing];
          const double p = truth >= 0 && rest > 0 ? next[static_cast<std::size_t>(truth)] / rest : 0.0;
          next_sum += -std::log(std::max(p, kFloor));
          steps += 1;
        }
      }
      const auto tasks = model->tasks();
      const double pt = seq.task >= 0 ? tasks[static_cast<std::size_t>(seq.task)] : 0.0;
      task_sum += -std::log(std::max(pt, kFloor));
      sequences += 1;
    }
  }
  return (sequences > 0 ? task_sum / sequences : 0.0) + (steps > 0 ? next_sum / steps : 0.0);
}

}  // namespace

corpus::TrainSettings with_chosen(corpus::TrainSettings s, const Chosen& c) {
  s.learn.backoff_scale = c.backoff_scale;
  s.learn.global_share = c.global_share;
  s.learn.switch_rate = c.switch_rate;
  s.learn.order = c.order;
  s.learn.context_scale = c.context_scale;
  if (c.deviation_threshold > 0) s.recognition.deviation_threshold = c.deviation_threshold;
  return s;
}

Chosen initial_choice(const corpus::TrainSettings& base) {
  Chosen c;
  c.backoff_scale = base.learn.backoff_scale;
  c.global_share = base.learn.global_share;
  c.switch_rate = base.learn.switch_rate;
  c.order = base.learn.order;
  c.context_scale = base.learn.context_scale;
  return c;
}

Chosen choose_hyperparameters(const corpus::Corpus& train, const corpus::TrainSettings& base) {
  Chosen best = initial_choice(base);
  if (base.learn.smoothing == dbn::Smoothing::kAddAlpha) return best;
  const std::vector<Fold> folds = inner_folds(train);
  if (folds.empty()) return best;
  best.objective = objective(folds, with_chosen(base, best));
  // One coordinate at a time, each over its grid, keeping the best value found so far of the others.
  const std::vector<double> scales = {0.1, 0.3, 1.0, 3.0, 10.0}, shares = {0.01, 0.05, 0.2, 0.5};
  const std::vector<double> switches = {0.0, 1e-4, 1e-2};
  // The order and lambda2's scale as one coordinate: order 1, or order 2 with each scale. It runs first
  // (the pair contexts change what the order-1 smoothing has to do) and again last, after the order-1
  // smoothing and the switch rate have moved.
  const std::vector<double> contexts = {0.0, 0.3, 1.0, 3.0, 10.0};  // 0: order 1; else order 2, this scale
  auto set = [](Chosen& c, int coordinate, double v) {
    if (coordinate == 0 || coordinate == 4) {
      c.order = v > 0 ? 2 : 1;
      if (v > 0) c.context_scale = v;
    }
    if (coordinate == 1) c.backoff_scale = v;
    if (coordinate == 2) c.global_share = v;
    if (coordinate == 3) c.switch_rate = v;
  };
  for (int coordinate = 0; coordinate < 5; ++coordinate) {
    const std::vector<double>& grid = coordinate == 1   ? scales
                                      : coordinate == 2 ? shares
                                      : coordinate == 3 ? switches
                                                        : contexts;
    const Chosen start = best;
    for (double v : grid) {
      Chosen c = start;
      set(c, coordinate, v);
      if (c.backoff_scale == start.backoff_scale && c.global_share == start.global_share &&
          c.switch_rate == start.switch_rate && c.order == start.order &&
          (c.order == 1 || c.context_scale == start.context_scale)) {
        continue;
      }
      c.objective = objective(folds, with_chosen(base, c));
      if (c.objective < best.objective) best = c;
    }
  }
  return best;
}

std::vector<InjectedSequence> inject_errors(const std::vector<corpus::Sequence>& test,
                                            const std::vector<corpus::Sequence>& donors, ErrorKind kind,
                                            double rate, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::vector<InjectedSequence> out;
  for (const corpus::Sequence& s : test) {
    InjectedSequence r;
    r.sequence = s;
    r.sequence.steps.clear();
    const auto& in = s.steps;
    const std::size_t n = in.size();
    auto same = [](const corpus::Step& a, const corpus::Step& b) { return a.action == b.action && a.object == b.object; };
    for (std::size_t k = 0; k < n; ++k) {
      const bool hit = coin(rng) < rate;
      if (hit && kind == ErrorKind::kDeletion && k + 1 < n && k > 0 && !same(in[k - 1], in[k + 1])) {
        // Step k is left out: the step after the gap is where the sequence goes wrong.
        r.sequence.steps.push_back(in[k + 1]);
        r.erroneous.push_back(true);
        ++k;
        continue;
      }
      if (hit && kind == ErrorKind::kSwap && k + 1 < n && !same(in[k], in[k + 1]) &&
          (k == 0 || !same(r.sequence.steps.back(), in[k + 1])) && (k + 2 >= n || !same(in[k], in[k + 2]))) {
        r.sequence.steps.push_back(in[k + 1]);
        r.sequence.steps.push_back(in[k]);
        r.erroneous.push_back(true);
        r.erroneous.push_back(true);
        ++k;
        continue;
      }
      if (hit && kind == ErrorKind::kInsertion) {
        // A step of a sequence of another task, not equal to its neighbours (the segmentation rule would
        // merge it).
        for (int attempt = 0; attempt < 20 && !donors.empty(); ++attempt) {
          const corpus::Sequence& d = donors[std::uniform_int_distribution<std::size_t>(0, donors.size() - 1)(rng)];
          if (d.task == s.task || d.steps.empty()) continue;
          const corpus::Step& st = d.steps[std::uniform_int_distribution<std::size_t>(0, d.steps.size() - 1)(rng)];
          if (same(st, in[k]) || (!r.sequence.steps.empty() && same(st, r.sequence.steps.back()))) continue;
          r.sequence.steps.push_back(st);
          r.erroneous.push_back(true);
          break;
        }
      }
      r.sequence.steps.push_back(in[k]);
      r.erroneous.push_back(false);
    }
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

// Surprise of every step of `injected` under `cfg`'s DBN, into the positive or negative scores.
void score_errors(const io::ModelConfig& cfg, const std::vector<InjectedSequence>& injected,
                  std::vector<double>& positive, std::vector<double>& negative) {
  corpus::Corpus c;
  c.source = "injected";
  for (const InjectedSequence& s : injected) c.sequences.push_back(s.sequence);
  const std::vector<TestSequence> test = make_test_set(c, cfg, 0.0, 1);
  auto model = dbn_of(cfg);
  for (std::size_t q = 0; q < test.size(); ++q) {
    model->reset();
    for (std::size_t t = 0; t < test[q].observed.size(); ++t) {
      model->observe(test[q].observed[t]);
      (injected[q].erroneous[t] ? positive : negative).push_back(model->surprise());
    }
  }
}

}  // namespace

double calibrate_deviation(const corpus::Corpus& train, const corpus::TrainSettings& settings, double rate,
                           unsigned long long seed) {
  const std::vector<Fold> folds = inner_folds(train);
  std::vector<double> positive, negative;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    const io::ModelConfig cfg = corpus::train_model(folds[f].train, settings);
    for (ErrorKind kind : kErrorKinds) {
      const auto injected = inject_errors(folds[f].test.sequences, folds[f].train.sequences, kind, rate,
                                          seed * 7919ULL + f * 31 + static_cast<unsigned>(kind));
      score_errors(cfg, injected, positive, negative);
    }
  }
  if (positive.empty()) return settings.recognition.deviation_threshold;
  // Best F1 over the thresholds between consecutive scores.
  std::vector<std::pair<double, int>> all;
  for (double v : positive) all.push_back({v, 1});
  for (double v : negative) all.push_back({v, 0});
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double tp = 0, fp = 0, best_f1 = -1, best = settings.recognition.deviation_threshold;
  const double np = static_cast<double>(positive.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    (all[k].second ? tp : fp) += 1;
    if (k + 1 < all.size() && all[k + 1].first == all[k].first) continue;
    const double f1 = 2 * tp / (tp + fp + np);
    if (f1 > best_f1) {
      best_f1 = f1;
      // Flag what is strictly above: halfway to the next lower score.
      best = k + 1 < all.size() ? (all[k].first + all[k + 1].first) / 2 : all[k].first - 1e-9;
    }
  }
  return best;
}

UnknownTaskResult UnknownTaskScores::result() const {
  UnknownTaskResult r;
  r.positives = positive.size();
  r.negatives = negative.size();
  r.auroc = auroc(positive, negative);
  r.unknown_recall = Metrics::ratio(recalled, static_cast<double>(positive.size()));
  r.false_unknown_rate = Metrics::ratio(false_unknown, static_cast<double>(negative.size()));
  return r;
}

SwitchResult SwitchScores::result() const {
  SwitchResult r;
  r.streams = static_cast<std::size_t>(streams);
  r.accuracy_after_switch = Metrics::ratio(accuracy, streams);
  r.mean_steps_to_recognise_second = Metrics::ratio(steps, streams);
  r.recognised_share = Metrics::ratio(recognised, streams);
  r.single_task_loss = Metrics::ratio(final_without - final_with, finals);
  return r;
}

ErrorKindResult ErrorScores::result() const {
  ErrorKindResult r;
  r.errors = positive.size();
  r.steps = positive.size() + negative.size();
  r.auroc = auroc(positive, negative);
  r.precision = Metrics::ratio(true_positive, flagged);
  r.recall = Metrics::ratio(true_positive, static_cast<double>(positive.size()));
  r.f1 = r.precision + r.recall > 0 ? 2 * r.precision * r.recall / (r.precision + r.recall) : 0.0;
  return r;
}

void unknown_task_fold(const Fold& fold, const corpus::TrainSettings& settings, UnknownTaskScores& out) {
  std::vector<std::string> names;
  for (const corpus::Sequence& s : fold.train.sequences)
    if (std::find(names.begin(), names.end(), s.task) == names.end()) names.push_back(s.task);
  if (names.size() < 3) return;  // one known task left is no recognition
  for (const std::string& left_out : names) {
    corpus::Corpus train;
    train.source = fold.train.source + " without " + left_out;
    for (const corpus::Sequence& s : fold.train.sequences)
      if (s.task != left_out) train.sequences.push_back(s);
    // The steps of the whole fold are the model's vocabulary (what perception can report); the tables
    // are counted from the known tasks' training sequences only.
    corpus::Corpus everything = fold.train;
    everything.sequences.insert(everything.sequences.end(), fold.test.sequences.begin(), fold.test.sequences.end());
    const io::ModelConfig cfg = corpus::train_model(train, settings, nullptr, &everything);
    const long unknown = cfg.model.unknown;
    if (unknown < 0) return;
    const std::vector<TestSequence> test = make_test_set(fold.test, cfg, 0.0, 1);
    auto model = dbn_of(cfg);
    for (std::size_t q = 0; q < test.size(); ++q) {
      if (test[q].observed.empty()) continue;
      model->reset();
      for (const Observation& o : test[q].observed) model->observe(o);
      const auto tasks = model->tasks();
      const bool positive = fold.test.sequences[q].task == left_out;
      const double p = tasks[static_cast<std::size_t>(unknown)];
      const bool top = static_cast<long>(argmax(tasks)) == unknown;
      (positive ? out.positive : out.negative).push_back(p);
      (positive ? out.recalled : out.false_unknown) += top ? 1 : 0;
    }
  }
}

void switch_fold(const Fold& fold, const corpus::TrainSettings& settings, std::size_t streams,
                 unsigned long long seed, SwitchScores& out) {
  corpus::TrainSettings switching = settings;
  if (!(switching.learn.restart_rate > 0)) switching.learn.restart_rate = kSwitchRestart;
  const io::ModelConfig cfg = corpus::train_model(fold.train, switching);
  corpus::TrainSettings still = settings;
  still.learn.restart_rate = 0.0;
  const io::ModelConfig without = corpus::train_model(fold.train, still);
  const std::vector<TestSequence> test = make_test_set(fold.test, cfg, 0.0, 1);
  // The single-task cost of switching: final accuracy with and without the restart.
  {
    auto with_model = dbn_of(cfg);
    auto without_model = dbn_of(without);
    for (const TestSequence& seq : test) {
      if (seq.observed.empty()) continue;
      with_model->reset();
      without_model->reset();
      for (const Observation& o : seq.observed) {
        with_model->observe(o);
        without_model->observe(o);
      }
      out.final_with += topk_credit(with_model->tasks(), seq.task, 1);
      out.final_without += topk_credit(without_model->tasks(), seq.task, 1);
      out.finals += 1;
    }
  }
  std::vector<std::size_t> usable;
  for (std::size_t q = 0; q < test.size(); ++q)
    if (!test[q].observed.empty() && test[q].task >= 0) usable.push_back(q);
  if (usable.size() < 2) return;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, usable.size() - 1);
  auto model = dbn_of(cfg);
  for (std::size_t n = 0; n < streams; ++n) {
    const TestSequence& a = test[usable[pick(rng)]];
    const TestSequence* b = nullptr;
    for (int attempt = 0; attempt < 100 && !b; ++attempt) {
      const TestSequence& c = test[usable[pick(rng)]];
      if (c.task != a.task) b = &c;
    }
    if (!b) continue;
    model->reset();
    for (const Observation& o : a.observed) model->observe(o);
    std::size_t recognised_at = 0;
    for (std::size_t t = 0; t < b->observed.size(); ++t) {
      model->observe(b->observed[t]);
      if (!recognised_at && static_cast<long>(argmax(model->tasks())) == b->task) recognised_at = t + 1;
    }
    out.streams += 1;
    out.accuracy += topk_credit(model->tasks(), b->task, 1);
    // A second task never on top counts its whole length.
    out.steps += static_cast<double>(recognised_at ? recognised_at : b->observed.size());
    out.recognised += recognised_at ? 1 : 0;
  }
}

void errors_fold(const Fold& fold, const corpus::TrainSettings& settings, double rate, double threshold,
                 unsigned long long seed, std::array<ErrorScores, 3>& out) {
  const io::ModelConfig cfg = corpus::train_model(fold.train, settings);
  for (ErrorKind kind : kErrorKinds) {
    const auto injected = inject_errors(fold.test.sequences, fold.train.sequences, kind, rate,
                                        seed + static_cast<unsigned>(kind));
    ErrorScores& e = out[static_cast<std::size_t>(kind)];
    const std::size_t p0 = e.positive.size(), n0 = e.negative.size();
    score_errors(cfg, injected, e.positive, e.negative);
    for (std::size_t k = p0; k < e.positive.size(); ++k) {
      e.flagged += e.positive[k] > threshold;
      e.true_positive += e.positive[k] > threshold;
    }
    for (std::size_t k = n0; k < e.negative.size(); ++k) e.flagged += e.negative[k] > threshold;
  }
}

}  // namespace taskrec::eval

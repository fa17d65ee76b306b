#pragma once
// The measures of `taskrec-dbn eval` (docs/real-data.md defines each), accumulated per model over test
// sequences and pooled over folds.
//
// Ties: when several tasks (or steps) share the largest probability, a model gets the expected credit of
// breaking the tie at random: 1/m if the truth is one of the m tied, so a uniform posterior scores
// 1/|T| and not 1 or 0 by index order. top-k is the same: with g entries strictly above the truth and e
// equal to it (itself included), credit = clamp((k - g) / e, 0, 1).
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "tools/eval/models.hpp"

namespace taskrec::eval {

inline constexpr std::array<std::size_t, 5> kAccuracySteps = {1, 2, 3, 5, 10};
// Task accuracy after t = 1..200 steps (the plot; EGTEA sessions have 152 steps on average).
inline constexpr std::size_t kCurveSteps = 200;
inline constexpr double kLogLossFloor = 1e-6;   // a probability below this counts as this in log loss

// The expected top-k credit of `truth` (-1: not in the distribution, credit 0).
double topk_credit(std::span<const double> p, long truth, std::size_t k);

struct Metrics {
  double sequences = 0, empty = 0, steps = 0;
  std::array<double, kAccuracySteps.size()> at_sum{}, at_count{};
  double final_sum = 0, final_count = 0;
  double recognized_correct = 0, recognized_wrong = 0, recognition_steps = 0;
  // Next step given that the person goes on: the prediction without `nothing`, renormalised, over the
  // steps whose successor is a real step.
  double next_count = 0, top1 = 0, top3 = 0, log_loss = 0, next_unseen = 0;
  // The raw prediction, `nothing` included, over every step with a successor (the measures before the
  // continuation ones: `*_with_end`).
  double with_end_count = 0, with_end_top1 = 0, with_end_top3 = 0, with_end_log_loss = 0;
  // End detection: after the last step, `nothing` top (hits) of `ends`; `nothing` top anywhere (called).
  double ends = 0, end_hits = 0, end_called = 0;
  std::array<double, kCurveSteps> curve_sum{}, curve_count{};

  void add(const Metrics& o);
  // The reported values (NaN when the denominator is 0).
  double accuracy_at(std::size_t index) const { return ratio(at_sum[index], at_count[index]); }
  double accuracy_final() const { return ratio(final_sum, final_count); }
  double share_correct() const { return ratio(recognized_correct, final_count); }
  double share_wrong() const { return ratio(recognized_wrong, final_count); }
  double mean_steps_to_recognition() const { return ratio(recognition_steps, recognized_correct); }
  double next_top1() const { return ratio(top1, next_count); }
  double next_top3() const { return ratio(top3, next_count); }
  double next_log_loss() const { return ratio(log_loss, next_count); }
  double next_top1_with_end() const { return ratio(with_end_top1, with_end_count); }
  double next_top3_with_end() const { return ratio(with_end_top3, with_end_count); }
  double next_log_loss_with_end() const { return ratio(with_end_log_loss, with_end_count); }
  double end_precision() const { return ratio(end_hits, end_called); }
  double end_recall() const { return ratio(end_hits, ends); }
  double curve(std::size_t t) const { return ratio(curve_sum[t], curve_count[t]); }
  static double ratio(double a, double b);
};

// One test sequence as the models see it: the observations (possibly noisy) and the truth.
struct TestSequence {
  long task = -1;                      // the true task in the model's vocabulary, -1 if training never saw it
  std::vector<Observation> observed;   // what the model is given, step by step
  std::vector<long> truth;             // the true subtask of each step (-1: unseen in training)
};

// Runs `model` over every sequence and adds its measures to `m`. `threshold`: recognition threshold.
// `nothing`: the end marker's index in the prediction (-1: none).
void evaluate_model(EvalModel& model, std::span<const TestSequence> test, double threshold, Metrics& m,
                    long nothing = 0);

// The area under the ROC curve of scores for positives against negatives (ties count half), NaN when
// either is empty.
double auroc(std::span<const double> positive, std::span<const double> negative);

}  // namespace taskrec::eval

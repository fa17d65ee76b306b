#pragma once
// The experiments of `taskrec-dbn eval` beyond the closed world, and the choice of the DBN's
// hyper-parameters from the training data (docs/real-data.md defines each measure):
//   choose_hyperparameters   inner cross-validation over a training part, never the test part;
//   unknown_task             leave one task out: train without it, is it the background task `unknown`?
//   switching                two real test sequences of different tasks joined: is the second recognised?
//   execution errors         steps deleted, swapped or inserted: does the surprise flag them?
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "tools/corpus/corpus.hpp"
#include "tools/corpus/corpus_model.hpp"

namespace taskrec::eval {

struct Fold;

// The hyper-parameters chosen for one fold, and the inner-CV objective they reached (the mean task log
// loss after the last step plus the mean next-step log loss, in nats).
struct Chosen {
  double backoff_scale = 1.0, global_share = 0.05, switch_rate = 0.0;
  unsigned order = 1;           // of the subtask chain (LearnOptions::order)
  double context_scale = 1.0;   // lambda2's Witten-Bell beta (order 2)
  double objective = 0.0;
  double deviation_threshold = 0.0;  // set by calibrate_deviation()
};

// Coordinate search over backoff_scale, global_share, switch_rate, the order (1 or 2) and, for order 2,
// context_scale, each from a short grid, by inner
// cross-validation over `train`'s groups (two inner folds; by sequence when there are fewer than two
// groups). `base` gives everything else. Returns base's values when `train` cannot be split.
Chosen choose_hyperparameters(const corpus::Corpus& train, const corpus::TrainSettings& base);
corpus::TrainSettings with_chosen(corpus::TrainSettings s, const Chosen& c);
// The values `base` gives, before any search.
Chosen initial_choice(const corpus::TrainSettings& base);

// Step-level scores of one kind of injected execution error.
enum class ErrorKind : unsigned char { kDeletion, kSwap, kInsertion };
constexpr std::array<ErrorKind, 3> kErrorKinds = {ErrorKind::kDeletion, ErrorKind::kSwap, ErrorKind::kInsertion};
constexpr const char* to_string(ErrorKind k) {
  return k == ErrorKind::kDeletion ? "deletion" : k == ErrorKind::kSwap ? "swap" : "insertion";
}

// A test sequence with errors of one kind injected at `rate` of its steps (seeded): deletion (step k left
// out; the step after the gap is the erroneous one), swap (steps k and k+1 exchanged; both erroneous),
// insertion (a step of a training sequence of another task put before step k; that step is erroneous).
// `erroneous[k]` labels step k of the result. `donors` are the training sequences insertions draw from.
struct InjectedSequence {
  corpus::Sequence sequence;
  std::vector<bool> erroneous;
};
std::vector<InjectedSequence> inject_errors(const std::vector<corpus::Sequence>& test,
                                            const std::vector<corpus::Sequence>& donors, ErrorKind kind,
                                            double rate, unsigned long long seed);

// The surprise threshold with the best F1 on errors injected (every kind, `rate`) into held-out parts of
// `train` (an inner split), the model trained on the rest with `settings`.
double calibrate_deviation(const corpus::Corpus& train, const corpus::TrainSettings& settings, double rate,
                           unsigned long long seed);

struct UnknownTaskResult {
  double auroc = 0, unknown_recall = 0, false_unknown_rate = 0;
  std::size_t positives = 0, negatives = 0;
};
struct SwitchResult {
  double accuracy_after_switch = 0, mean_steps_to_recognise_second = 0, recognised_share = 0;
  double single_task_loss = 0;
  std::size_t streams = 0;
};
struct ErrorKindResult {
  double auroc = 0, precision = 0, recall = 0, f1 = 0;
  std::size_t errors = 0, steps = 0;
};

// Accumulators over folds.
struct UnknownTaskScores {
  std::vector<double> positive, negative;  // p(unknown) after the last step
  double recalled = 0, false_unknown = 0;
  UnknownTaskResult result() const;
};
struct SwitchScores {
  double streams = 0, accuracy = 0, steps = 0, recognised = 0;
  double final_with = 0, final_without = 0, finals = 0;
  SwitchResult result() const;
};
struct ErrorScores {
  std::vector<double> positive, negative;  // surprise per step
  double true_positive = 0, flagged = 0;
  ErrorKindResult result() const;
};

// The restart rate of the switch experiment when the settings have none: a switch every 10,000 slices.
inline constexpr double kSwitchRestart = 1e-4;

// One fold of each experiment, added to the accumulators. `settings`: the fold's chosen settings; the
// switch experiment runs them with their restart rate, or kSwitchRestart when it is 0, against the same
// settings without a restart (single_task_loss).
void unknown_task_fold(const Fold& fold, const corpus::TrainSettings& settings, UnknownTaskScores& out);
void switch_fold(const Fold& fold, const corpus::TrainSettings& settings, std::size_t streams,
                 unsigned long long seed, SwitchScores& out);
void errors_fold(const Fold& fold, const corpus::TrainSettings& settings, double rate, double threshold,
                 unsigned long long seed, std::array<ErrorScores, 3>& out);

}  // namespace taskrec::eval

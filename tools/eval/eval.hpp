#pragma once
// `taskrec-dbn eval`: train on each fold's training part, run every model over its test part, pool the
// measures over folds (each test sequence counts once), and optionally repeat on noisy observations.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "tools/corpus/corpus.hpp"
#include "tools/corpus/corpus_model.hpp"
#include "tools/eval/experiments.hpp"
#include "tools/eval/metrics.hpp"

namespace taskrec::eval {

struct Fold {
  std::string name;
  corpus::Corpus train, test;
};

// K folds with no group (or, by_sequence, no sequence) in two of them: groups sorted by size, largest
// first, each into the fold with the fewest sequences so far (ties: the lowest fold). Throws CorpusError
// when K < 2 or there are fewer groups than K.
std::vector<Fold> folds_by_group(const corpus::Corpus& c, std::size_t k, bool by_sequence);
// Folds from split lists: every DIR/test.split<N>.bundle (N = 1, 2, ...) is the test part of fold N, the
// rest of the corpus its training part. A line names a sequence id or a source file that an importer
// turned into one (corpus::sequence_id_for_source); a line naming no sequence is an error (file:line).
// Groups found on both sides of a split are reported to `log`.
std::vector<Fold> folds_from_splits(const corpus::Corpus& c, const std::string& dir, std::ostream& log);

struct EvalOptions {
  corpus::TrainSettings train;
  std::vector<double> noise;  // rates for the noise experiment (empty: none)
  // > 0: also run `dbn_exact_switch`, the DBN whose task transition is P(T_t = T_{t-1}) = 1 - switch_rate
  // whatever S_t (learned with dbn::TaskSwitching::kFixed).
  double switch_rate = 0;
  unsigned long long seed = 1;
  // Choose the back-off DBN's hyper-parameters per fold by inner cross-validation over its training part
  // (choose_hyperparameters()); false: `train`'s values as given.
  bool choose = true;
  bool unknown_task = false;    // the leave-one-task-out experiment, with this prior of `unknown`
  double unknown_prior = 0.05;
  std::size_t switches = 0;     // > 0: that many joined streams per fold
  double errors = 0;            // > 0: execution errors injected at this rate of the steps
};

struct ModelResult {
  std::string model;
  Metrics metrics;
};

struct NoiseResult {
  double rate = 0;
  std::vector<ModelResult> models;  // dbn_exact, dbn_exact_corrected, bigram
};

struct EvalResult {
  std::size_t sequences = 0, tasks = 0, steps = 0, folds = 0;
  std::size_t unseen_test_steps = 0;   // test steps whose (action, object) pair its training part lacked
  std::size_t unseen_test_tasks = 0;   // test sequences whose task its training part lacked
  // dbn_exact, dbn_bk, dbn_add_alpha (the add-alpha DBN of the paper's learning), prior, bag, bigram,
  // ngram_kn, ngram_kn2 (, dbn_exact_switch)
  std::vector<ModelResult> models;
  std::vector<NoiseResult> noise;
  std::vector<Chosen> chosen;          // per fold
  bool has_unknown = false, has_switch = false, has_errors = false;
  UnknownTaskResult unknown_task;
  SwitchResult switching;
  std::array<ErrorKindResult, 3> errors;
  double error_rate = 0;
  double seconds = 0;
};


// Progress (one line per fold) goes to `progress`.
EvalResult run_eval(const std::vector<Fold>& folds, const EvalOptions& options, std::ostream& progress);

// Noise: every observed action and object is replaced with probability `rate` by another label of the
// model's vocabulary drawn uniformly (the true one excluded). Deterministic in `seed`.
std::vector<TestSequence> make_test_set(const corpus::Corpus& test, const io::ModelConfig& model, double rate,
                                        unsigned long long seed, std::size_t* unseen_steps = nullptr,
                                        std::size_t* unseen_tasks = nullptr);

// The table (`taskrec-dbn eval` without --json), the JSON object (with --json), and the plots.
void write_table(std::ostream& out, const EvalResult& r);
void write_json(std::ostream& out, const EvalResult& r);
// DIR/task_accuracy_vs_steps.png, and DIR/noise.png when the noise experiment ran; returns the files.
std::vector<std::string> write_plots(const std::string& dir, const EvalResult& r, const std::string& title);

}  // namespace taskrec::eval

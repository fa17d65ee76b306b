#pragma once
// The models compared by `taskrec-dbn eval`, behind one interface: after each observed step, a posterior
// over the tasks and a one-step prediction over the subtasks of the training vocabulary (`nothing`
// included). All are learned from the same training sequences (io::ModelConfig::sequences, each ending
// with `nothing`) with the same add-alpha smoothing.
//   dbn_exact, dbn_bk  the task DBN (algo/dbn) with exact or Boyen-Koller filtering;
//   prior              the training frequencies of the tasks and of the steps, whatever is observed;
//   bag                naive Bayes over the steps seen, order ignored: P(T | s_1..t) ∝ P(T) Π P(s_k | T);
//                      next step: Σ_T P(T | ·) P(s | T);
//   bigram             one first-order Markov chain over the steps per task, P(T | ·) ∝ P(T) P(s_1 | T)
//                      Π P(s_k | s_{k-1}, T); next step: Σ_T P(T | ·) P(s | s_t, T).
// A step unseen in training (subtask -1) leaves a baseline's posterior unchanged (its factor is 1 for
// every task); after it, bigram predicts from the task's step frequencies (bag's P(s | T)). The DBN gets
// such a step as evidence: labels it knows one-hot, a label it does not know as `unknown` (uniform).
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "algo/dbn/filter.hpp"
#include "firmware_like/io/model_config.hpp"

namespace taskrec::eval {

// One observed step, as indices into the model's vocabularies (-1: not in them).
struct Observation {
  long action = -1, object = -1;
  long subtask = -1;  // the (action, object) pair as a subtask of the model, -1 when it is none
};

class EvalModel {
 public:
  virtual ~EvalModel() = default;
  virtual const std::string& name() const = 0;
  virtual void reset() = 0;
  virtual void observe(const Observation& o) = 0;
  virtual std::span<const double> tasks() const = 0;  // P(T_t | steps 1..t)
  virtual std::span<const double> next() const = 0;   // P(S_{t+1} | steps 1..t)
  // -ln p(observation t | observations 1..t-1) of the last step (the DBN's surprise); NaN for a model
  // without one.
  virtual double surprise() const { return std::numeric_limits<double>::quiet_NaN(); }
};

struct DbnSettings {
  dbn::Engine engine = dbn::Engine::kExact;
  // > 0: every observation is a soft vector, 1 - noise on the observed label and noise spread evenly over
  // the others (how an n-best classifier output looks); 0: hard labels.
  double noise = 0.0;
  // The paper's correction (algo/dbn/correction.hpp) before the update: the filter then sees the corrected
  // label, one-hot, instead of the classifier's vector.
  bool correction = false;
  double correction_floor = 0.01;
};

std::unique_ptr<EvalModel> make_dbn(const io::ModelConfig& cfg, const DbnSettings& settings, std::string name);
std::unique_ptr<EvalModel> make_prior(const io::ModelConfig& cfg);
std::unique_ptr<EvalModel> make_bag(const io::ModelConfig& cfg);
std::unique_ptr<EvalModel> make_bigram(const io::ModelConfig& cfg);
// ngram_kn: per task an interpolated Kneser-Ney n-gram (order 3, or 2 for `ngram_kn2`) over the steps,
// P(T | ·) ∝ P(T) Π P_KN(s_k | s_{k-2}, s_{k-1}, T); next step Σ_T P(T | ·) P_KN(s | history, T).
std::unique_ptr<EvalModel> make_ngram_kn(const io::ModelConfig& cfg, std::size_t order = 3);

}  // namespace taskrec::eval

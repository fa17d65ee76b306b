#include "tools/eval/models.hpp"

#include <cmath>
#include <unordered_map>

#include "algo/dbn/correction.hpp"

namespace taskrec::eval {

namespace {

class DbnModel final : public EvalModel {
 public:
  DbnModel(const io::ModelConfig& cfg, const DbnSettings& s, std::string name)
      : cfg_(cfg), s_(s), name_(std::move(name)), filter_(cfg.model, s.engine, cfg.recognition.filter) {}
  const std::string& name() const override { return name_; }
  void reset() override { filter_.reset(); }
  void observe(const Observation& o) override {
    const dbn::TaskModel& m = cfg_.model;
    e_.reset(m.objects(), m.actions());
    fill(e_.object.data(), m.objects(), o.object);
    fill(e_.action.data(), m.actions(), o.action);
    if (s_.correction) {
      const auto predicted = filter_.predicted_subtasks();
      const dbn::Corrected co = dbn::correct(m, dbn::Channel::kObject, predicted, e_.object.data(), s_.correction_floor);
      const dbn::Corrected ca = dbn::correct(m, dbn::Channel::kAction, predicted, e_.action.data(), s_.correction_floor);
      e_.set_object(co.label);
      e_.set_action(ca.label);
    }
    filter_.update(e_);  // evidence built here is always valid; an inconsistent slice is floored by the filter
  }
  std::span<const double> tasks() const override { return filter_.task_belief(); }
  std::span<const double> next() const override { return filter_.predicted_subtasks(); }

 private:
  void fill(double* v, std::size_t n, long label) const {
    if (label < 0 || n < 2) {
      for (std::size_t k = 0; k < n; ++k) v[k] = 1.0 / static_cast<double>(n);
      return;
    }
    const double off = s_.noise / static_cast<double>(n - 1);
    for (std::size_t k = 0; k < n; ++k) v[k] = off;
    v[label] = 1.0 - s_.noise;
  }

  const io::ModelConfig& cfg_;
  DbnSettings s_;
  std::string name_;
  dbn::TaskFilter filter_;
  dbn::Evidence e_;
};

// Shared counts of the baselines, smoothed with the model's alpha.
struct Counts {
  std::size_t T = 0, S = 0;
  double a = 0;
  std::vector<double> task_prior;   // [i]
  std::vector<double> step_freq;    // [s]: all steps of all training sequences, `nothing` included
  std::vector<double> task_step;    // [i * S + s]: P(s | i), occurrences in sequences of task i
  std::vector<double> first;        // [i * S + s]: P(s_1 = s | i)
  // Bigram transitions: background per (i, s) plus listed counts.
  std::vector<double> from_total;   // [i * S + s]: n(i, s, ·)
  std::vector<std::unordered_map<std::uint32_t, double>> listed;  // [i * S + s] -> s2 -> n(i, s, s2)

  explicit Counts(const io::ModelConfig& cfg) {
    const dbn::TaskModel& m = cfg.model;
    T = m.tasks();
    S = m.subtasks();
    a = cfg.learn.alpha;
    task_prior.assign(T, 0);
    step_freq.assign(S, 0);
    task_step.assign(T * S, 0);
    first.assign(T * S, 0);
    from_total.assign(T * S, 0);
    listed.resize(T * S);
    std::vector<double> n_task(T, 0), n_steps(T, 0);
    double total = 0;
    for (const io::NamedSequence& ns : cfg.sequences) {
      const auto& seq = ns.sequence;
      const std::size_t i = seq.task;
      n_task[i] += 1;
      first[i * S + seq.subtasks[0]] += 1;
      for (std::size_t t = 0; t < seq.subtasks.size(); ++t) {
        const std::uint32_t s = seq.subtasks[t];
        step_freq[s] += 1;
        task_step[i * S + s] += 1;
        n_steps[i] += 1;
        total += 1;
        if (t > 0) {
          from_total[i * S + seq.subtasks[t - 1]] += 1;
          listed[i * S + seq.subtasks[t - 1]][s] += 1;
        }
      }
    }
    const double N = static_cast<double>(cfg.sequences.size());
    const double dT = static_cast<double>(T), dS = static_cast<double>(S);
    for (std::size_t i = 0; i < T; ++i) task_prior[i] = (n_task[i] + a) / (N + a * dT);
    for (std::size_t s = 0; s < S; ++s) step_freq[s] = (step_freq[s] + a) / (total + a * dS);
    for (std::size_t i = 0; i < T; ++i) {
      for (std::size_t s = 0; s < S; ++s) {
        task_step[i * S + s] = (task_step[i * S + s] + a) / (n_steps[i] + a * dS);
        first[i * S + s] = (first[i * S + s] + a) / (n_task[i] + a * dS);
      }
    }
  }
  double transition(std::size_t i, std::size_t s, std::size_t s2) const {
    const auto& row = listed[i * S + s];
    auto it = row.find(static_cast<std::uint32_t>(s2));
    return ((it == row.end() ? 0.0 : it->second) + a) / (from_total[i * S + s] + a * static_cast<double>(S));
  }
};

// Normalises log-weights into probabilities.
void softmax(const std::vector<double>& logw, std::vector<double>& p) {
  double mx = -INFINITY;
  for (double v : logw) mx = std::max(mx, v);
  double z = 0;
  for (std::size_t k = 0; k < logw.size(); ++k) z += p[k] = std::exp(logw[k] - mx);
  for (double& v : p) v /= z;
}

class BaselineModel : public EvalModel {
 public:
  BaselineModel(const io::ModelConfig& cfg, std::string name) : c_(cfg), name_(std::move(name)) {
    logw_.assign(c_.T, 0);
    tasks_.assign(c_.T, 0);
    next_.assign(c_.S, 0);
  }
  const std::string& name() const override { return name_; }
  std::span<const double> tasks() const override { return tasks_; }
  std::span<const double> next() const override { return next_; }

 protected:
  Counts c_;
  std::string name_;
  std::vector<double> logw_, tasks_, next_;
};

class PriorModel final : public BaselineModel {
 public:
  explicit PriorModel(const io::ModelConfig& cfg) : BaselineModel(cfg, "prior") {
    tasks_ = c_.task_prior;
    next_ = c_.step_freq;
  }
  void reset() override {}
  void observe(const Observation&) override {}
};

class BagModel final : public BaselineModel {
 public:
  explicit BagModel(const io::ModelConfig& cfg) : BaselineModel(cfg, "bag") { reset(); }
  void reset() override {
    for (std::size_t i = 0; i < c_.T; ++i) logw_[i] = std::log(c_.task_prior[i]);
  }
  void observe(const Observation& o) override {
    if (o.subtask >= 0) {
      for (std::size_t i = 0; i < c_.T; ++i) logw_[i] += std::log(c_.task_step[i * c_.S + static_cast<std::size_t>(o.subtask)]);
    }
    softmax(logw_, tasks_);
    std::fill(next_.begin(), next_.end(), 0.0);
    for (std::size_t i = 0; i < c_.T; ++i)
      for (std::size_t s = 0; s < c_.S; ++s) next_[s] += tasks_[i] * c_.task_step[i * c_.S + s];
  }
};

class BigramModel final : public BaselineModel {
 public:
  explicit BigramModel(const io::ModelConfig& cfg) : BaselineModel(cfg, "bigram") { reset(); }
  void reset() override {
    for (std::size_t i = 0; i < c_.T; ++i) logw_[i] = std::log(c_.task_prior[i]);
    previous_ = -1;
    first_ = true;
  }
  void observe(const Observation& o) override {
    const std::size_t S = c_.S;
    if (o.subtask >= 0) {
      const std::size_t s = static_cast<std::size_t>(o.subtask);
      for (std::size_t i = 0; i < c_.T; ++i) {
        const double p = first_ ? c_.first[i * S + s]
                         : previous_ < 0 ? c_.task_step[i * S + s]
                                         : c_.transition(i, static_cast<std::size_t>(previous_), s);
        logw_[i] += std::log(p);
      }
    }
    first_ = false;
    previous_ = o.subtask;
    softmax(logw_, tasks_);
    std::fill(next_.begin(), next_.end(), 0.0);
    for (std::size_t i = 0; i < c_.T; ++i) {
      const double w = tasks_[i];
      if (previous_ < 0) {
        for (std::size_t s = 0; s < S; ++s) next_[s] += w * c_.task_step[i * S + s];
        continue;
      }
      const std::size_t row = i * S + static_cast<std::size_t>(previous_);
      const double denom = c_.from_total[row] + c_.a * static_cast<double>(S);
      const double bg = w * c_.a / denom;
      for (std::size_t s = 0; s < S; ++s) next_[s] += bg;
      for (const auto& [s2, n] : c_.listed[row]) next_[s2] += w * n / denom;
    }
  }

 private:
  long previous_ = -1;
  bool first_ = true;
};

}  // namespace

std::unique_ptr<EvalModel> make_dbn(const io::ModelConfig& cfg, const DbnSettings& s, std::string name) {
  return std::make_unique<DbnModel>(cfg, s, std::move(name));
}
std::unique_ptr<EvalModel> make_prior(const io::ModelConfig& cfg) { return std::make_unique<PriorModel>(cfg); }
std::unique_ptr<EvalModel> make_bag(const io::ModelConfig& cfg) { return std::make_unique<BagModel>(cfg); }
std::unique_ptr<EvalModel> make_bigram(const io::ModelConfig& cfg) { return std::make_unique<BigramModel>(cfg); }

}  // namespace taskrec::eval

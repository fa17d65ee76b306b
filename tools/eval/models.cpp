#include "tools/eval/models.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "algo/dbn/correction.hpp"
#include "algo/dbn/recognizer.hpp"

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
    // Evidence built here is always valid; an inconsistent slice is floored by the filter.
    surprise_ = dbn::surprise_of(filter_.update(e_).evidence_probability);
  }
  double surprise() const override { return surprise_; }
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
  double surprise_ = 0.0;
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


// Interpolated Kneser-Ney n-gram of order 3 (or 2) per task over the steps, with a start symbol S padding
// the history. Discounts per order from the training counts, D = n1 / (n1 + 2 n2) (Ney, Essen and Kneser),
// each task's own. The lowest order is the continuation distribution interpolated with the uniform over
// the |S| steps, so no step is impossible.
class KneserNey {
 public:
  KneserNey(std::size_t S, std::size_t order) : S_(S), order_(order) {}
  void add(const std::vector<std::uint32_t>& seq) {
    std::uint64_t u = S_, v = S_;  // the start symbol
    for (std::uint32_t w : seq) {
      if (order_ >= 3) bump(c3_, key(u, v, w), ctx3_, key2(u, v), fan3_);
      bump(c2_, key2(v, w), ctx2_, v, fan2_);
      u = v;
      v = w;
    }
  }
  void finish() {
    // Continuation counts of the middle order: N1+(., v, w), and of the lowest: N1+(., w).
    if (order_ >= 3) {
      for (const auto& entry : c3_) cc2_[entry.first % (base() * base())] += 1;  // distinct u before (v, w)
    } else {
      cc2_ = c2_;  // order 2: the middle order is the highest, with its own counts
    }
    for (const auto& [vw, n] : cc2_) {
      cctx2_[vw / base()] += n;
      cfan2_[vw / base()] += 1;
    }
    for (const auto& entry : c2_) {
      cc1_[entry.first % base()] += 1;  // distinct v before w
      cc1_total_ += 1;
    }
    d3_ = discount(c3_);
    d2_ = discount(cc2_);
    d1_ = discount(cc1_);
  }
  // P(w | u, v).
  double p(std::uint64_t u, std::uint64_t v, std::uint64_t w) const {
    const double p1 = lowest(w);
    const double p2 = middle(v, w, p1);
    if (order_ < 3) return p2;
    auto ctx = ctx3_.find(key2(u, v));
    if (ctx == ctx3_.end()) return p2;
    auto c = c3_.find(key(u, v, w));
    const double count = c == c3_.end() ? 0.0 : c->second;
    const double n = ctx->second, fan = fan3_.at(key2(u, v));
    return std::max(count - d3_, 0.0) / n + d3_ * fan / n * p2;
  }
  // The whole distribution over w after (u, v) into `out` (size S), each entry as p().
  void distribution(std::uint64_t u, std::uint64_t v, std::vector<double>& out) const {
    for (std::size_t w = 0; w < S_; ++w) out[w] = p(u, v, w);
  }
  std::uint64_t start() const { return S_; }

 private:
  std::uint64_t base() const { return S_ + 1; }
  std::uint64_t key(std::uint64_t u, std::uint64_t v, std::uint64_t w) const { return (u * base() + v) * base() + w; }
  std::uint64_t key2(std::uint64_t v, std::uint64_t w) const { return v * base() + w; }
  static void bump(std::unordered_map<std::uint64_t, double>& c, std::uint64_t k,
                   std::unordered_map<std::uint64_t, double>& ctx, std::uint64_t context,
                   std::unordered_map<std::uint64_t, double>& fan) {
    if (c[k]++ == 0) fan[context] += 1;
    ctx[context] += 1;
  }
  static double discount(const std::unordered_map<std::uint64_t, double>& c) {
    double n1 = 0, n2 = 0;
    for (const auto& [k, n] : c) {
      (void)k;
      n1 += n == 1;
      n2 += n == 2;
    }
    return n1 + n2 > 0 ? std::clamp(n1 / (n1 + 2.0 * n2), 0.05, 0.95) : 0.5;
  }
  double lowest(std::uint64_t w) const {
    const double uniform = 1.0 / static_cast<double>(S_);
    if (cc1_total_ <= 0) return uniform;
    auto it = cc1_.find(w);
    const double n = it == cc1_.end() ? 0.0 : it->second;
    return std::max(n - d1_, 0.0) / cc1_total_ + d1_ * static_cast<double>(cc1_.size()) / cc1_total_ * uniform;
  }
  double middle(std::uint64_t v, std::uint64_t w, double p1) const {
    auto ctx = cctx2_.find(v);
    if (ctx == cctx2_.end()) return p1;
    auto c = cc2_.find(key2(v, w));
    const double count = c == cc2_.end() ? 0.0 : c->second;
    return std::max(count - d2_, 0.0) / ctx->second + d2_ * cfan2_.at(v) / ctx->second * p1;
  }

  std::size_t S_, order_;
  std::unordered_map<std::uint64_t, double> c3_, ctx3_, fan3_, c2_, ctx2_, fan2_;
  std::unordered_map<std::uint64_t, double> cc2_, cctx2_, cfan2_, cc1_;
  double cc1_total_ = 0, d3_ = 0.5, d2_ = 0.5, d1_ = 0.5;
};

class KneserNeyModel final : public BaselineModel {
 public:
  KneserNeyModel(const io::ModelConfig& cfg, std::size_t order, std::string name) : BaselineModel(cfg, std::move(name)) {
    for (std::size_t i = 0; i < c_.T; ++i) chains_.emplace_back(c_.S, order);
    for (const io::NamedSequence& ns : cfg.sequences) chains_[ns.sequence.task].add(ns.sequence.subtasks);
    for (KneserNey& k : chains_) k.finish();
    dist_.assign(c_.S, 0.0);
    reset();
  }
  void reset() override {
    for (std::size_t i = 0; i < c_.T; ++i) logw_[i] = std::log(c_.task_prior[i]);
    u_ = v_ = chains_.empty() ? 0 : chains_[0].start();
  }
  void observe(const Observation& o) override {
    // An unseen step is a history the counts do not have: the chain backs off past it.
    const std::uint64_t w = o.subtask >= 0 ? static_cast<std::uint64_t>(o.subtask) : chains_[0].start();
    if (o.subtask >= 0) {
      for (std::size_t i = 0; i < c_.T; ++i) logw_[i] += std::log(chains_[i].p(u_, v_, w));
    }
    u_ = v_;
    v_ = w;
    softmax(logw_, tasks_);
    std::fill(next_.begin(), next_.end(), 0.0);
    for (std::size_t i = 0; i < c_.T; ++i) {
      chains_[i].distribution(u_, v_, dist_);
      for (std::size_t s = 0; s < c_.S; ++s) next_[s] += tasks_[i] * dist_[s];
    }
  }

 private:
  std::vector<KneserNey> chains_;
  std::vector<double> dist_;
  std::uint64_t u_ = 0, v_ = 0;
};

}  // namespace

std::unique_ptr<EvalModel> make_dbn(const io::ModelConfig& cfg, const DbnSettings& s, std::string name) {
  return std::make_unique<DbnModel>(cfg, s, std::move(name));
}
std::unique_ptr<EvalModel> make_prior(const io::ModelConfig& cfg) { return std::make_unique<PriorModel>(cfg); }
std::unique_ptr<EvalModel> make_bag(const io::ModelConfig& cfg) { return std::make_unique<BagModel>(cfg); }
std::unique_ptr<EvalModel> make_bigram(const io::ModelConfig& cfg) { return std::make_unique<BigramModel>(cfg); }
std::unique_ptr<EvalModel> make_ngram_kn(const io::ModelConfig& cfg, std::size_t order) {
  return std::make_unique<KneserNeyModel>(cfg, order, order >= 3 ? "ngram_kn" : "ngram_kn2");
}

}  // namespace taskrec::eval

#include "tools/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace taskrec::eval {

namespace {
bool same(double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max(std::fabs(a), std::fabs(b)); }
}  // namespace

double topk_credit(std::span<const double> p, long truth, std::size_t k) {
  if (truth < 0 || static_cast<std::size_t>(truth) >= p.size()) return 0.0;
  const double v = p[static_cast<std::size_t>(truth)];
  double above = 0, equal = 0;
  for (double q : p) {
    if (same(q, v)) {
      equal += 1;
    } else if (q > v) {
      above += 1;
    }
  }
  const double credit = (static_cast<double>(k) - above) / equal;
  return std::clamp(credit, 0.0, 1.0);
}

double Metrics::ratio(double a, double b) { return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN(); }

void Metrics::add(const Metrics& o) {
  sequences += o.sequences;
  empty += o.empty;
  steps += o.steps;
  for (std::size_t k = 0; k < at_sum.size(); ++k) {
    at_sum[k] += o.at_sum[k];
    at_count[k] += o.at_count[k];
  }
  final_sum += o.final_sum;
  final_count += o.final_count;
  recognized_correct += o.recognized_correct;
  recognized_wrong += o.recognized_wrong;
  recognition_steps += o.recognition_steps;
  next_count += o.next_count;
  top1 += o.top1;
  top3 += o.top3;
  log_loss += o.log_loss;
  next_unseen += o.next_unseen;
  with_end_count += o.with_end_count;
  with_end_top1 += o.with_end_top1;
  with_end_top3 += o.with_end_top3;
  with_end_log_loss += o.with_end_log_loss;
  ends += o.ends;
  end_hits += o.end_hits;
  end_called += o.end_called;
  for (std::size_t t = 0; t < curve_sum.size(); ++t) {
    curve_sum[t] += o.curve_sum[t];
    curve_count[t] += o.curve_count[t];
  }
}

double auroc(std::span<const double> positive, std::span<const double> negative) {
  if (positive.empty() || negative.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, int>> all;
  all.reserve(positive.size() + negative.size());
  for (double v : positive) all.push_back({v, 1});
  for (double v : negative) all.push_back({v, 0});
  std::sort(all.begin(), all.end());
  // Mann-Whitney: the sum of the positives' ranks, tied values sharing their mean rank.
  double rank_sum = 0;
  for (std::size_t k = 0; k < all.size();) {
    std::size_t e = k;
    while (e < all.size() && all[e].first == all[k].first) ++e;
    const double mean_rank = (static_cast<double>(k + 1) + static_cast<double>(e)) / 2.0;
    for (std::size_t q = k; q < e; ++q) rank_sum += all[q].second ? mean_rank : 0.0;
    k = e;
  }
  const double np = static_cast<double>(positive.size()), nn = static_cast<double>(negative.size());
  return (rank_sum - np * (np + 1) / 2.0) / (np * nn);
}

namespace {
// Whether `nothing` is the single most probable entry (ties with it count as not calling the end).
bool end_on_top(std::span<const double> p, long nothing) {
  if (nothing < 0) return false;
  const double v = p[static_cast<std::size_t>(nothing)];
  for (std::size_t s = 0; s < p.size(); ++s)
    if (static_cast<long>(s) != nothing && !(p[s] < v)) return false;
  return true;
}
}  // namespace

void evaluate_model(EvalModel& model, std::span<const TestSequence> test, double threshold, Metrics& m,
                    long nothing) {
  std::vector<double> going_on;
  for (const TestSequence& seq : test) {
    m.sequences += 1;
    const std::size_t n = seq.observed.size();
    if (n == 0) {
      m.empty += 1;
      continue;
    }
    m.steps += static_cast<double>(n);
    model.reset();
    bool recognized = false;
    for (std::size_t t = 0; t < n; ++t) {
      model.observe(seq.observed[t]);
      const auto tasks = model.tasks();
      const double credit = topk_credit(tasks, seq.task, 1);
      const std::size_t steps = t + 1;
      for (std::size_t k = 0; k < kAccuracySteps.size(); ++k) {
        if (kAccuracySteps[k] == steps) {
          m.at_sum[k] += credit;
          m.at_count[k] += 1;
        }
      }
      if (t < kCurveSteps) {
        m.curve_sum[t] += credit;
        m.curve_count[t] += 1;
      }
      if (t + 1 == n) {
        m.final_sum += credit;
        m.final_count += 1;
      }
      if (!recognized) {
        std::size_t best = 0;
        for (std::size_t i = 1; i < tasks.size(); ++i) best = tasks[i] > tasks[best] ? i : best;
        if (tasks[best] > threshold) {  // threshold >= 0.5 makes the task above it unique
          recognized = true;
          if (static_cast<long>(best) == seq.task) {
            m.recognized_correct += 1;
            m.recognition_steps += static_cast<double>(steps);
          } else {
            m.recognized_wrong += 1;
          }
        }
      }
      const auto next = model.next();
      const bool called = end_on_top(next, nothing);
      m.end_called += called ? 1 : 0;
      if (t + 1 == n) {
        m.ends += 1;
        m.end_hits += called ? 1 : 0;
      }
      const long truth = t + 1 < n ? seq.truth[t + 1] : -1;
      if (t + 1 < n) {
        m.with_end_count += 1;
        m.with_end_top1 += topk_credit(next, truth, 1);
        m.with_end_top3 += topk_credit(next, truth, 3);
        const double p = truth >= 0 ? next[static_cast<std::size_t>(truth)] : 0.0;
        m.with_end_log_loss += -std::log(std::max(p, kLogLossFloor));
      }
      if (t + 1 < n && truth != nothing) {
        // The prediction given that the person goes on: `nothing` removed, the rest renormalised.
        going_on.assign(next.begin(), next.end());
        double rest = 1.0;
        if (nothing >= 0) {
          rest -= going_on[static_cast<std::size_t>(nothing)];
          going_on[static_cast<std::size_t>(nothing)] = 0.0;
        }
        const double z = rest > 0 ? rest : 1.0;
        for (double& v : going_on) v /= z;
        m.next_count += 1;
        m.top1 += topk_credit(going_on, truth, 1);
        m.top3 += topk_credit(going_on, truth, 3);
        const double p = truth >= 0 ? going_on[static_cast<std::size_t>(truth)] : 0.0;
        m.log_loss += -std::log(std::max(p, kLogLossFloor));
        if (truth < 0) m.next_unseen += 1;
      }
    }
  }
}

}  // namespace taskrec::eval

#pragma once
// Brute-force enumeration of the unrolled task DBN: every (T_1..T_n, S_1..S_n) path, its probability from
// the model's reference accessors (not the filter's code), summed; the restart of a switching model included. Small models only: (|T||S|)^n paths.
#include <cmath>
#include <functional>
#include <vector>

#include "algo/dbn/evidence.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::testing {

// P(e_t | S_t = s) for hard or soft evidence, from the channel's reference probabilities.
inline double evidence_likelihood(const dbn::TaskModel& m, const dbn::Evidence& e, std::size_t s) {
  double po = 0.0, pa = 0.0, so = 0.0, sa = 0.0;
  for (std::size_t o = 0; o < m.objects(); ++o) {
    po += m.object_channel.probability(m.subtask_object[s], o) * e.object[o];
    so += e.object[o];
  }
  for (std::size_t a = 0; a < m.actions(); ++a) {
    pa += m.action_channel.probability(m.subtask_action[s], a) * e.action[a];
    sa += e.action[a];
  }
  return (po / so) * (pa / sa);
}

// Sums and products in long double (64-bit mantissa), so that the truth's own rounding over millions of
// paths stays far below the 1e-12 the filter is held to.
struct BruteForce {
  std::vector<long double> joint;  // p(T_n, S_n, e_1..n) unnormalised, [s * T + i]
  long double evidence = 0.0;      // p(e_1..n)
  double normalised(std::size_t k) const { return static_cast<double>(joint[k] / evidence); }
};

// Enumerates every path of n = evidence.size() slices (n >= 1); `with_evidence[k]` false treats slice k
// as unobserved (for predictions).
inline BruteForce enumerate(const dbn::TaskModel& m, const std::vector<dbn::Evidence>& evidence,
                            const std::vector<bool>& with_evidence) {
  const std::size_t T = m.tasks(), S = m.subtasks(), n = evidence.size();
  BruteForce out;
  out.joint.assign(S * T, 0.0);
  std::vector<std::size_t> task(n), sub(n);
  std::function<void(std::size_t, long double)> walk = [&](std::size_t t, long double p) {
    if (t == n) {
      out.joint[sub[n - 1] * T + task[n - 1]] += p;
      out.evidence += p;
      return;
    }
    for (std::size_t i = 0; i < T; ++i) {
      for (std::size_t s = 0; s < S; ++s) {
        long double q = t == 0 ? static_cast<long double>(m.initial(i, s))
                               : static_cast<long double>(m.joint_transition(task[t - 1], sub[t - 1], i, s));
        if (with_evidence[t]) q *= evidence_likelihood(m, evidence[t], s);
        if (q == 0.0) continue;
        task[t] = i;
        sub[t] = s;
        walk(t + 1, p * q);
      }
    }
  };
  walk(0, 1.0);
  return out;
}

}  // namespace taskrec::testing

#include "algo/actions/train.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::actions {
namespace {

constexpr std::size_t D = capacity::kMaxFeatureDims;

Status check(const std::vector<FeatureSequence>& sequences, std::size_t dims, std::size_t states,
             std::size_t mixtures = 1) {
  if (sequences.empty() || dims == 0 || states == 0 || mixtures == 0) return Status::kInvalidArgument;
  if (dims > capacity::kMaxFeatureDims || states > capacity::kMaxHmmStates || mixtures > capacity::kMaxMixtures) {
    return Status::kCapacityExceeded;
  }
  for (const auto& s : sequences) {
    if (s.frames < states || s.values.size() != s.frames * dims) return Status::kInvalidArgument;
    for (double v : s.values) {
      if (!std::isfinite(v)) return Status::kInvalidArgument;
    }
  }
  return Status::kOk;
}

// The centroid (of `count`, D apart) nearest to `x` in the distance scaled by each feature's global variance.
std::size_t nearest_centroid(const double* x, const std::vector<double>& centroid, std::size_t count,
                             std::size_t dims, const std::vector<double>& gvar) {
  std::size_t best = 0;
  double best_d = INFINITY;
  for (std::size_t k = 0; k < count; ++k) {
    double dist = 0;
    for (std::size_t d = 0; d < dims; ++d) {
      const double r = x[d] - centroid[k * D + d];
      dist += r * r / gvar[d];
    }
    if (dist < best_d) {
      best_d = dist;
      best = k;
    }
  }
  return best;
}

// Splits the frames of state k (`x`: a pointer to each frame's `dims` values) into `mixtures` k-means
// clusters and writes them as its components. The metric is scaled by the global variance `gvar`, as the
// states' is.
void split_state(const std::vector<const double*>& x, std::size_t dims, std::size_t mixtures,
                 const std::vector<double>& gvar, const TrainingOptions& options, std::size_t k, GaussianHmm& out) {
  const std::size_t n = x.size();
  const std::size_t M = mixtures;
  // Seeds: the frames sorted along the feature of largest relative spread, cut into M equal parts.
  std::size_t axis = 0;
  double widest = -1;
  for (std::size_t d = 0; d < dims; ++d) {
    double m = 0, q = 0;
    for (const double* p : x) m += p[d];
    m /= static_cast<double>(n);
    for (const double* p : x) q += (p[d] - m) * (p[d] - m);
    if (q / gvar[d] > widest) {
      widest = q / gvar[d];
      axis = d;
    }
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a][axis] < x[b][axis]; });
  std::vector<double> centroid(M * D, 0.0), cnt(M, 0.0), sum(M * D), sq(M * D);
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t m = r * M / n;
    cnt[m] += 1;
    for (std::size_t d = 0; d < dims; ++d) centroid[m * D + d] += x[order[r]][d];
  }
  for (std::size_t m = 0; m < M; ++m) {
    for (std::size_t d = 0; d < dims; ++d) {
      // A part with no frame (fewer frames than components) starts at the state's centroid, not at 0.
      centroid[m * D + d] = cnt[m] > 0 ? centroid[m * D + d] / cnt[m] : out.mu(k, d);
    }
  }
  for (std::size_t it = 0; it <= options.kmeans_iterations; ++it) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(sq.begin(), sq.end(), 0.0);
    std::fill(cnt.begin(), cnt.end(), 0.0);
    for (const double* p : x) {
      const std::size_t best = nearest_centroid(p, centroid, M, dims, gvar);
      cnt[best] += 1;
      for (std::size_t d = 0; d < dims; ++d) {
        sum[best * D + d] += p[d];
        sq[best * D + d] += p[d] * p[d];
      }
    }
    if (it == options.kmeans_iterations) break;
    for (std::size_t m = 0; m < M; ++m) {
      if (cnt[m] == 0) continue;
      for (std::size_t d = 0; d < dims; ++d) centroid[m * D + d] = sum[m * D + d] / cnt[m];
    }
  }
  out.mixtures = M;
  std::array<double, D> state_var{};
  for (std::size_t d = 0; d < dims; ++d) state_var[d] = out.var(k, d, 0);
  for (std::size_t m = 0; m < M; ++m) {
    out.w(k, m) = (cnt[m] + 1) / (static_cast<double>(n) + static_cast<double>(M));
    for (std::size_t d = 0; d < dims; ++d) {
      double v = state_var[d];  // the state's spread, for a component of one frame or none
      if (cnt[m] > 1) {
        const double mean = sum[m * D + d] / cnt[m];
        v = sq[m * D + d] / cnt[m] - mean * mean;
      }
      out.mu(k, d, m) = centroid[m * D + d];
      out.var(k, d, m) = std::max(v, options.variance_floor);
    }
  }
}

}  // namespace

Status kmeans_initialise(const std::vector<FeatureSequence>& sequences, std::size_t dims,
                         const TrainingOptions& options, GaussianHmm& out) {
  const std::size_t S = options.states;
  if (const Status s = check(sequences, dims, S, options.mixtures); s != Status::kOk) return s;
  std::vector<double> centroid(S * D, 0.0);
  std::vector<double> n(S, 0.0);
  std::size_t total_frames = 0;
  for (const auto& seq : sequences) {
    total_frames += seq.frames;
    for (std::size_t t = 0; t < seq.frames; ++t) {
      const std::size_t k = t * S / seq.frames;
      n[k] += 1;
      for (std::size_t d = 0; d < dims; ++d) centroid[k * D + d] += seq.values[t * dims + d];
    }
  }
  for (std::size_t k = 0; k < S; ++k) {
    for (std::size_t d = 0; d < dims; ++d) centroid[k * D + d] /= n[k];
  }
  // The global variance per feature: the distance metric of k-means and the fallback of an empty cluster.
  std::vector<double> gmean(dims, 0.0), gvar(dims, 0.0);
  for (const auto& seq : sequences) {
    for (std::size_t t = 0; t < seq.frames; ++t) {
      for (std::size_t d = 0; d < dims; ++d) gmean[d] += seq.values[t * dims + d];
    }
  }
  for (std::size_t d = 0; d < dims; ++d) gmean[d] /= static_cast<double>(total_frames);
  for (const auto& seq : sequences) {
    for (std::size_t t = 0; t < seq.frames; ++t) {
      for (std::size_t d = 0; d < dims; ++d) {
        const double r = seq.values[t * dims + d] - gmean[d];
        gvar[d] += r * r;
      }
    }
  }
  for (std::size_t d = 0; d < dims; ++d) {
    gvar[d] = std::max(gvar[d] / static_cast<double>(total_frames), options.variance_floor);
  }
  std::vector<double> sum(S * D), sq(S * D);
  std::vector<std::vector<const double*>> members(options.mixtures > 1 ? S : 0);
  for (std::size_t it = 0; it <= options.kmeans_iterations; ++it) {
    const bool last = it == options.kmeans_iterations;
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(sq.begin(), sq.end(), 0.0);
    std::fill(n.begin(), n.end(), 0.0);
    for (const auto& seq : sequences) {
      for (std::size_t t = 0; t < seq.frames; ++t) {
        const double* x = &seq.values[t * dims];
        const std::size_t best = nearest_centroid(x, centroid, S, dims, gvar);
        n[best] += 1;
        if (last && !members.empty()) members[best].push_back(x);
        for (std::size_t d = 0; d < dims; ++d) {
          sum[best * D + d] += x[d];
          sq[best * D + d] += x[d] * x[d];
        }
      }
    }
    if (it == options.kmeans_iterations) break;  // the last pass only gathers the clusters' statistics
    for (std::size_t k = 0; k < S; ++k) {
      if (n[k] == 0) continue;  // an empty cluster keeps its centroid
      for (std::size_t d = 0; d < dims; ++d) centroid[k * D + d] = sum[k * D + d] / n[k];
    }
  }
  const double mean_length = static_cast<double>(total_frames) / static_cast<double>(sequences.size());
  out = make_left_to_right(S, dims, mean_length / static_cast<double>(S));
  for (std::size_t k = 0; k < S; ++k) {
    for (std::size_t d = 0; d < dims; ++d) {
      out.mu(k, d) = centroid[k * D + d];
      double v = gvar[d];
      if (n[k] > 1) {
        const double m = sum[k * D + d] / n[k];
        v = sq[k * D + d] / n[k] - m * m;
      }
      out.var(k, d) = std::max(v, options.variance_floor);
    }
  }
  if (options.mixtures > 1) {
    for (std::size_t k = 0; k < S; ++k) {
      if (members[k].empty()) {
        // A state no frame chose: every component is the state's centroid, equally weighted.
        out.mixtures = options.mixtures;
        for (std::size_t m = 0; m < options.mixtures; ++m) {
          out.w(k, m) = 1.0 / static_cast<double>(options.mixtures);
          for (std::size_t d = 0; d < dims; ++d) {
            out.mu(k, d, m) = out.mu(k, d);
            out.var(k, d, m) = out.var(k, d);
          }
        }
      } else {
        split_state(members[k], dims, options.mixtures, gvar, options, k, out);
      }
    }
  }
  return validate(out);
}

Status baum_welch_step(const std::vector<FeatureSequence>& sequences, const TrainingOptions& options,
                       GaussianHmm& hmm, double& log_likelihood, std::size_t* skipped) {
  const std::size_t S = hmm.states;
  const std::size_t dims = hmm.dims;
  if (const Status s = check(sequences, dims, S); s != Status::kOk) return s;
  if (const Status s = validate(hmm); s != Status::kOk) return s;
  const std::size_t M = hmm.mixtures;
  std::vector<double> num_a(S * S, 0.0), den_a(S, 0.0), g_sum(S * M, 0.0), x_sum(S * M * D, 0.0),
      x_sq(S * M * D, 0.0);
  log_likelihood = 0;
  std::vector<double> alpha, beta, b, c, resp;
  std::size_t left_out = 0;
  for (const auto& seq : sequences) {
    const std::size_t T = seq.frames;
    alpha.assign(T * S, 0.0);
    beta.assign(T * S, 0.0);
    b.assign(T * S, 0.0);
    c.assign(T, 0.0);
    if (M > 1) resp.assign(T * S * M, 0.0);
    // Emissions scaled per frame by the largest among the states a path can be in (alpha's support); the
    // shifts are added back to the likelihood. A state outside the support gets at most 1: its alpha is 0.
    double shift = 0;
    bool explained = true;
    for (std::size_t t = 0; t < T; ++t) {
      double m = -INFINITY;
      for (std::size_t j = 0; j < S; ++j) {
        double pre = 0;
        if (t == 0) {
          pre = hmm.initial[j];
        } else {
          for (std::size_t i = 0; i < S; ++i) pre += alpha[(t - 1) * S + i] * hmm.a(i, j);
        }
        alpha[t * S + j] = pre;
        // With mixtures each component's share of the emission (its responsibility) is kept for the M-step.
        b[t * S + j] = hmm.log_emission(j, &seq.values[t * dims], M > 1 ? &resp[(t * S + j) * M] : nullptr);
        if (pre > 0) m = std::max(m, b[t * S + j]);
      }
      if (!std::isfinite(m)) {
        explained = false;
        break;
      }
      double sum = 0;
      for (std::size_t j = 0; j < S; ++j) {
        b[t * S + j] = std::exp(std::min(b[t * S + j] - m, 0.0));
        alpha[t * S + j] *= b[t * S + j];
        sum += alpha[t * S + j];
      }
      if (!(sum > 0)) {
        explained = false;
        break;
      }
      c[t] = sum;
      shift += m;
      for (std::size_t j = 0; j < S; ++j) alpha[t * S + j] /= sum;
    }
    // End condition: any state, or the last only (then p = alpha_T(last)).
    double end_p = 1;
    for (std::size_t j = 0; j < S; ++j) {
      beta[(T - 1) * S + j] = (options.end == EndRule::kAnyState || j == S - 1) ? 1.0 : 0.0;
    }
    if (options.end == EndRule::kFinalState) {
      end_p = explained ? alpha[(T - 1) * S + S - 1] : 0.0;
    }
    if (!explained || !(end_p > 0)) {
      ++left_out;
      continue;
    }
    for (std::size_t t = T - 1; t-- > 0;) {
      for (std::size_t i = 0; i < S; ++i) {
        double s = 0;
        for (std::size_t j = 0; j < S; ++j) s += hmm.a(i, j) * b[(t + 1) * S + j] * beta[(t + 1) * S + j];
        beta[t * S + i] = s / c[t + 1];
      }
    }
    double ll = shift + std::log(end_p);
    for (std::size_t t = 0; t < T; ++t) ll += std::log(c[t]);
    log_likelihood += ll;
    // gamma_t(j) = alpha_t(j) beta_t(j) / end_p; xi_t(i,j) = alpha_t(i) a_ij b_{t+1}(j) beta_{t+1}(j) / (c_{t+1} end_p).
    for (std::size_t t = 0; t < T; ++t) {
      for (std::size_t j = 0; j < S; ++j) {
        const double g = alpha[t * S + j] * beta[t * S + j] / end_p;
        if (t + 1 < T) den_a[j] += g;
        for (std::size_t m = 0; m < M; ++m) {
          const double gm = M == 1 ? g : g * resp[(t * S + j) * M + m];
          g_sum[j * M + m] += gm;
          for (std::size_t d = 0; d < dims; ++d) {
            const double x = seq.values[t * dims + d];
            x_sum[(j * M + m) * D + d] += gm * x;
            x_sq[(j * M + m) * D + d] += gm * x * x;
          }
        }
      }
      if (t + 1 < T) {
        for (std::size_t i = 0; i < S; ++i) {
          for (std::size_t j = i; j < std::min(S, i + 2); ++j) {
            num_a[i * S + j] += alpha[t * S + i] * hmm.a(i, j) * b[(t + 1) * S + j] * beta[(t + 1) * S + j] /
                                (c[t + 1] * end_p);
          }
        }
      }
    }
  }
  if (skipped) *skipped = left_out;
  if (left_out == sequences.size()) return Status::kInconsistent;
  // M-step. The start stays in state 0 (left-to-right); a state never visited keeps its parameters.
  for (std::size_t i = 0; i < S; ++i) {
    if (den_a[i] > 0) {
      double row = 0;
      for (std::size_t j = i; j < std::min(S, i + 2); ++j) row += num_a[i * S + j];
      if (row > 0) {
        for (std::size_t j = i; j < std::min(S, i + 2); ++j) hmm.a(i, j) = num_a[i * S + j] / row;
      }
    }
    double g_state = 0;
    for (std::size_t m = 0; m < M; ++m) g_state += g_sum[i * M + m];
    if (!(g_state > 0)) continue;
    // A component no frame chose keeps its parameters, with weight 0.
    for (std::size_t m = 0; m < M; ++m) {
      const double gm = g_sum[i * M + m];
      if (M > 1) hmm.w(i, m) = gm / g_state;
      if (!(gm > 0)) continue;
      for (std::size_t d = 0; d < dims; ++d) {
        const double mean = x_sum[(i * M + m) * D + d] / gm;
        hmm.mu(i, d, m) = mean;
        hmm.var(i, d, m) = std::max(x_sq[(i * M + m) * D + d] / gm - mean * mean, options.variance_floor);
      }
    }
  }
  return validate(hmm);
}

FeatureScaling feature_scaling(const std::vector<FeatureSequence>& sequences, std::size_t dims) {
  FeatureScaling f;
  std::size_t n = 0;
  for (const auto& x : sequences) {
    for (std::size_t t = 0; t < x.frames; ++t) {
      for (std::size_t d = 0; d < dims; ++d) f.centre[d] += x.values[t * dims + d];
    }
    n += x.frames;
  }
  const double frames = static_cast<double>(n > 0 ? n : 1);
  for (std::size_t d = 0; d < dims; ++d) f.centre[d] /= frames;
  for (const auto& x : sequences) {
    for (std::size_t t = 0; t < x.frames; ++t) {
      for (std::size_t d = 0; d < dims; ++d) {
        const double r = x.values[t * dims + d] - f.centre[d];
        f.spread[d] += r * r;
      }
    }
  }
  for (std::size_t d = 0; d < capacity::kMaxFeatureDims; ++d) {
    f.spread[d] = d < dims ? std::sqrt(f.spread[d] / frames) : 1.0;
    if (!(f.spread[d] > 1e-9)) f.spread[d] = 1.0;  // a constant feature: left as it is
  }
  return f;
}

void standardise(std::vector<FeatureSequence>& sequences, const FeatureScaling& f, std::size_t dims) {
  for (auto& x : sequences) {
    for (std::size_t t = 0; t < x.frames; ++t) {
      for (std::size_t d = 0; d < dims; ++d) {
        x.values[t * dims + d] = (x.values[t * dims + d] - f.centre[d]) / f.spread[d];
      }
    }
  }
}

void unstandardise(GaussianHmm& h, const FeatureScaling& f) {
  for (std::size_t j = 0; j < h.states; ++j) {
    for (std::size_t m = 0; m < h.mixtures; ++m) {
      for (std::size_t d = 0; d < h.dims; ++d) {
        h.mu(j, d, m) = h.mu(j, d, m) * f.spread[d] + f.centre[d];
        h.var(j, d, m) *= f.spread[d] * f.spread[d];
      }
    }
  }
}

Status train_gesture_hmm(const std::vector<FeatureSequence>& sequences, std::size_t dims,
                         const TrainingOptions& options, GaussianHmm& out, TrainingReport* report) {
  if (const Status s = kmeans_initialise(sequences, dims, options, out); s != Status::kOk) return s;
  std::size_t frames = 0;
  for (const auto& s : sequences) frames += s.frames;
  double previous = -INFINITY;
  for (std::size_t it = 0; it < options.max_iterations; ++it) {
    double ll = 0;
    std::size_t left_out = 0;
    const Status s = baum_welch_step(sequences, options, out, ll, &left_out);
    if (s != Status::kOk) return s;
    if (report) {
      report->log_likelihood.push_back(ll);
      report->iterations = it + 1;
      report->left_out = left_out;
    }
    if ((ll - previous) / static_cast<double>(frames) < options.tolerance) break;
    previous = ll;
  }
  return Status::kOk;
}

}  // namespace taskrec::actions

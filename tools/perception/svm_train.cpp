#include "tools/perception/svm_train.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

namespace taskrec::tools {

void standardisation(const std::vector<float>& x, std::size_t dims, std::vector<float>& mean, std::vector<float>& scale) {
  const std::size_t n = x.size() / dims;
  mean.assign(dims, 0.0f);
  scale.assign(dims, 1.0f);
  for (std::size_t a = 0; a < dims; ++a) {
    double s = 0, s2 = 0;
    for (std::size_t i = 0; i < n; ++i) s += x[i * dims + a];
    const double m = s / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) s2 += (x[i * dims + a] - m) * (x[i * dims + a] - m);
    const double sd = std::sqrt(s2 / static_cast<double>(n));
    mean[a] = static_cast<float>(m);
    scale[a] = sd > 1e-9 ? static_cast<float>(1.0 / sd) : 1.0f;
  }
}

cv::Ptr<cv::ml::SVM> train_opencv(const std::vector<float>& z, const std::vector<int>& y, std::size_t dims,
                                  objects::SvmKernel kernel, double c, double gamma) {
  const int n = static_cast<int>(y.size());
  cv::Mat samples(n, static_cast<int>(dims), CV_32F, const_cast<float*>(z.data()));
  cv::Mat labels(n, 1, CV_32S, const_cast<int*>(y.data()));
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(kernel == objects::SvmKernel::kLinear ? cv::ml::SVM::LINEAR : cv::ml::SVM::RBF);
  svm->setC(c);
  if (kernel == objects::SvmKernel::kRbf) svm->setGamma(gamma);
  svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 10000, 1e-6));
  svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, labels));
  return svm;
}

void export_opencv(const cv::ml::SVM& svm, std::size_t classes, std::size_t dims, objects::SvmKernel kernel,
                   double gamma, objects::SvmModel& out) {
  out = objects::SvmModel{};
  out.classes = classes;
  out.dims = dims;
  out.kernel = kernel;
  out.gamma = static_cast<float>(gamma);
  out.mean.assign(dims, 0.0f);
  out.scale.assign(dims, 1.0f);
  const cv::Mat sv = svm.getSupportVectors();  // linear: one compressed vector per decision function
  for (int r = 0; r < sv.rows; ++r)
    for (int a = 0; a < sv.cols; ++a) out.support.push_back(sv.at<float>(r, a));
  const std::size_t pairs = classes * (classes - 1) / 2;
  out.begin.push_back(0);
  for (std::size_t p = 0; p < pairs; ++p) {
    cv::Mat alpha, index;
    const double rho = svm.getDecisionFunction(static_cast<int>(p), alpha, index);
    out.rho.push_back(static_cast<float>(rho));
    for (int e = 0; e < alpha.cols * alpha.rows; ++e) {
      out.alpha.push_back(static_cast<float>(alpha.at<double>(e)));
      out.sv_index.push_back(static_cast<std::uint32_t>(index.at<int>(e)));
    }
    out.begin.push_back(static_cast<std::uint32_t>(out.alpha.size()));
    out.platt_a.push_back(-1.0f);
    out.platt_b.push_back(0.0f);
  }
}

void fit_platt(const std::vector<double>& dec, const std::vector<bool>& positive, double& A, double& B) {
  // libsvm's sigmoid_train.
  const std::size_t l = dec.size();
  double prior1 = 0, prior0 = 0;
  for (bool p : positive) (p ? prior1 : prior0) += 1;
  const int max_iter = 100;
  const double min_step = 1e-10, sigma = 1e-12, eps = 1e-5;
  const double hi = (prior1 + 1.0) / (prior1 + 2.0), lo = 1 / (prior0 + 2.0);
  std::vector<double> t(l);
  A = 0.0;
  B = std::log((prior0 + 1.0) / (prior1 + 1.0));
  double fval = 0.0;
  for (std::size_t i = 0; i < l; ++i) {
    t[i] = positive[i] ? hi : lo;
    const double fApB = dec[i] * A + B;
    fval += fApB >= 0 ? t[i] * fApB + std::log(1 + std::exp(-fApB)) : (t[i] - 1) * fApB + std::log(1 + std::exp(fApB));
  }
  for (int iter = 0; iter < max_iter; ++iter) {
    double h11 = sigma, h22 = sigma, h21 = 0, g1 = 0, g2 = 0;
    for (std::size_t i = 0; i < l; ++i) {
      const double fApB = dec[i] * A + B;
      double p, q;
      if (fApB >= 0) {
        p = std::exp(-fApB) / (1.0 + std::exp(-fApB));
        q = 1.0 / (1.0 + std::exp(-fApB));
      } else {
        p = 1.0 / (1.0 + std::exp(fApB));
        q = std::exp(fApB) / (1.0 + std::exp(fApB));
      }
      const double d2 = p * q;
      h11 += dec[i] * dec[i] * d2;
      h22 += d2;
      h21 += dec[i] * d2;
      const double d1 = t[i] - p;
      g1 += dec[i] * d1;
      g2 += d1;
    }
    if (std::fabs(g1) < eps && std::fabs(g2) < eps) break;
    const double det = h11 * h22 - h21 * h21;
    const double dA = -(h22 * g1 - h21 * g2) / det, dB = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * dA + g2 * dB;
    double step = 1;
    while (step >= min_step) {
      const double newA = A + step * dA, newB = B + step * dB;
      double newf = 0.0;
      for (std::size_t i = 0; i < l; ++i) {
        const double fApB = dec[i] * newA + newB;
        newf += fApB >= 0 ? t[i] * fApB + std::log(1 + std::exp(-fApB))
                          : (t[i] - 1) * fApB + std::log(1 + std::exp(fApB));
      }
      if (newf < fval + 0.0001 * step * gd) {
        A = newA, B = newB, fval = newf;
        break;
      }
      step /= 2.0;
    }
    if (step < min_step) break;
  }
}

bool train_svm(const std::vector<float>& x, const std::vector<int>& y, std::size_t dims, std::size_t classes,
               const SvmTrainOptions& o, objects::SvmModel& out, SvmTrainReport& report, std::string& error) {
  const std::size_t n = y.size();
  if (n == 0 || x.size() != n * dims || classes < 2) {
    error = "train_svm: no data, or sizes that do not match";
    return false;
  }
  std::vector<float> mean, scale;
  standardisation(x, dims, mean, scale);
  std::vector<float> z(x.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < dims; ++a) z[i * dims + a] = (x[i * dims + a] - mean[a]) * scale[a];
  // Folds: stratified, by a seeded shuffle within each class.
  std::vector<int> fold(n);
  {
    std::uint64_t s = o.seed;
    auto rnd = [&s]() {
      std::uint64_t v = (s += 0x9E3779B97F4A7C15ull);
      v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
      v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
      return v ^ (v >> 31);
    };
    for (std::size_t c = 0; c < classes; ++c) {
      std::vector<std::size_t> idx;
      for (std::size_t i = 0; i < n; ++i)
        if (y[i] == static_cast<int>(c)) idx.push_back(i);
      for (std::size_t i = idx.size(); i > 1; --i) std::swap(idx[i - 1], idx[rnd() % i]);
      for (std::size_t i = 0; i < idx.size(); ++i) fold[idx[i]] = static_cast<int>(i % static_cast<std::size_t>(o.folds));
    }
  }
  const std::size_t pairs = classes * (classes - 1) / 2;
  const std::vector<double> gammas =
      o.kernel == objects::SvmKernel::kRbf ? o.gamma_grid : std::vector<double>{0.0};
  double best_acc = -1;
  std::vector<std::vector<double>> best_dec;
  std::vector<std::vector<bool>> best_pos;
  std::vector<float> best_sample_dec;  // n x pairs: each sample's decision values from the fold without it
  for (double c : o.c_grid) {
    for (double g : gammas) {
      const double gamma = g / static_cast<double>(dims);
      std::vector<std::vector<double>> dec(pairs);
      std::vector<std::vector<bool>> pos(pairs);
      std::vector<float> sample_dec(n * pairs);
      std::size_t right = 0;
      for (int f = 0; f < o.folds; ++f) {
        std::vector<float> zt;
        std::vector<int> yt;
        for (std::size_t i = 0; i < n; ++i)
          if (fold[i] != f) {
            zt.insert(zt.end(), z.begin() + static_cast<long>(i * dims), z.begin() + static_cast<long>((i + 1) * dims));
            yt.push_back(y[i]);
          }
        // Every class must be in the training folds for OpenCV's pair order to hold.
        cv::Ptr<cv::ml::SVM> svm = train_opencv(zt, yt, dims, o.kernel, c, gamma);
        objects::SvmModel m;
        export_opencv(*svm, classes, dims, o.kernel, gamma, m);
        objects::SvmClassifier run;
        if (run.configure(m) != Status::kOk) {
          error = "train_svm: the exported model does not configure";
          return false;
        }
        std::vector<float> fv(pairs);
        for (std::size_t i = 0; i < n; ++i) {
          if (fold[i] != f) continue;
          run.decision_values(&z[i * dims], fv.data());
          std::copy(fv.begin(), fv.end(), sample_dec.begin() + static_cast<long>(i * pairs));
          std::vector<int> votes(classes, 0);
          std::size_t p = 0;
          for (std::size_t a = 0; a < classes; ++a)
            for (std::size_t b = a + 1; b < classes; ++b, ++p) {
              ++votes[fv[p] > 0 ? a : b];
              if (y[i] == static_cast<int>(a) || y[i] == static_cast<int>(b)) {
                dec[p].push_back(fv[p]);
                pos[p].push_back(y[i] == static_cast<int>(a));
              }
            }
          const int vote = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
          right += vote == y[i];
        }
      }
      const double acc = static_cast<double>(right) / static_cast<double>(n);
      if (acc > best_acc) {
        best_acc = acc;
        report.c = c;
        report.gamma = gamma;
        best_dec = dec;
        best_pos = pos;
        best_sample_dec = sample_dec;
      }
    }
  }
  report.cv_accuracy = best_acc;
  cv::Ptr<cv::ml::SVM> svm = train_opencv(z, y, dims, o.kernel, report.c, report.gamma);
  export_opencv(*svm, classes, dims, o.kernel, report.gamma, out);
  out.mean = mean;
  out.scale = scale;
  for (std::size_t p = 0; p < pairs; ++p) {
    double a = -1, b = 0;
    fit_platt(best_dec[p], best_pos[p], a, b);
    out.platt_a[p] = static_cast<float>(a);
    out.platt_b[p] = static_cast<float>(b);
  }
  // The power t of the coupled probabilities: the one minimising the negative log-likelihood of the
  // cross-validated samples (golden-section search over log t in [log 0.5, log 20]).
  std::vector<float> prob(classes);
  const auto nll = [&](double t) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      objects::probabilities_from_decisions(&best_sample_dec[i * pairs], out.platt_a.data(), out.platt_b.data(),
                                            static_cast<float>(t), classes, prob.data());
      s -= std::log(std::max(1e-12f, prob[static_cast<std::size_t>(y[i])]));
    }
    return s;
  };
  double lo = std::log(0.5), hi = std::log(20.0);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 40; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (nll(std::exp(a)) < nll(std::exp(b)))
      hi = b;
    else
      lo = a;
  }
  out.power = static_cast<float>(std::exp(0.5 * (lo + hi)));
  report.power = out.power;
  return true;
}

bool evaluate_held_out(const objects::ObjectModel& model, const std::vector<float>& xt, const std::vector<int>& yt,
                       HeldOutReport& out) {
  const std::size_t classes = model.classes, dims = objects::kDescriptorLength;
  auto recognizer = std::make_unique<objects::ObjectRecognizer>();
  if (recognizer->configure(model) != Status::kOk) return false;
  out = HeldOutReport{};
  out.confusion.assign(classes, std::vector<int>(classes, 0));
  constexpr int kBins = 10;
  double bin_conf[kBins] = {}, bin_right[kBins] = {};
  for (std::size_t i = 0; i < yt.size(); ++i) {
    objects::ClassProbability best[1];
    recognizer->classify(&xt[i * dims], best, 1);
    out.distance.push_back(recognizer->nearest_support_distance());
    const int truth = yt[i];
    const bool known = recognizer->known();
    out.unknown += known ? 0 : 1;
    if (known) ++out.confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(best[0].label)];
    const bool ok = known && best[0].label == truth;
    out.right += ok;
    const int b = std::min(kBins - 1, static_cast<int>(best[0].p * kBins));
    bin_conf[b] += best[0].p;
    bin_right[b] += ok;
    out.nll -= std::log(std::max(1e-12f, recognizer->probabilities()[truth]));
  }
  out.scored = yt.size();
  if (out.scored == 0) return true;
  for (int b = 0; b < kBins; ++b) out.ece += std::fabs(bin_right[b] - bin_conf[b]) / static_cast<double>(out.scored);
  out.nll /= static_cast<double>(out.scored);
  return true;
}

float unknown_threshold(std::vector<float> distances, double quantile) {
  if (distances.empty()) return 0.0f;
  std::sort(distances.begin(), distances.end());
  const double at = quantile * static_cast<double>(distances.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, distances.size() - 1);
  const double w = at - static_cast<double>(lo);
  return static_cast<float>((1.0 - w) * distances[lo] + w * distances[hi]);
}

double auroc(const std::vector<float>& positive, const std::vector<float>& negative) {
  if (positive.empty() || negative.empty()) return 0.5;
  // Mann-Whitney: the share of (positive, negative) pairs ordered right, over the sorted negatives.
  std::vector<float> neg = negative;
  std::sort(neg.begin(), neg.end());
  double wins = 0;
  for (float p : positive) {
    const auto below = std::lower_bound(neg.begin(), neg.end(), p) - neg.begin();
    const auto upto = std::upper_bound(neg.begin(), neg.end(), p) - neg.begin();
    wins += static_cast<double>(below) + 0.5 * static_cast<double>(upto - below);
  }
  return wins / (static_cast<double>(positive.size()) * static_cast<double>(neg.size()));
}

}  // namespace taskrec::tools

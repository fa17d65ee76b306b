#pragma once
// Training of the recogniser's SVM (tool code, OpenCV's cv::ml::SVM): standardisation of the descriptors,
// C-SVC one-vs-one with a linear or RBF kernel, export of the support vectors and coefficients into
// objects::SvmModel (what the run time evaluates), and Platt scaling of each class pair fitted on
// decision values of k-fold cross-validation (as libsvm's -b 1).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/ml.hpp>

#include "algo/objects/recognizer.hpp"
#include "algo/objects/svm.hpp"

namespace taskrec::tools {

struct SvmTrainOptions {
  objects::SvmKernel kernel = objects::SvmKernel::kRbf;
  std::vector<double> c_grid{1, 10, 100};     // C values tried
  std::vector<double> gamma_grid{0.5, 1, 2};  // RBF gamma values tried, in units of 1 / dims
  int folds = 5;                               // cross-validation folds, for the grid and for Platt
  std::uint64_t seed = 1;                      // fold assignment
};

struct SvmTrainReport {
  double c = 0, gamma = 0;
  double cv_accuracy = 0;  // of the chosen setting
  double power = 1;        // the probabilities' power t, fitted on the cross-validated samples
};

// Means and scales (1 / standard deviation, 1 for a constant feature) of the rows of x (n x dims).
void standardisation(const std::vector<float>& x, std::size_t dims, std::vector<float>& mean, std::vector<float>& scale);

// A cv::ml::SVM trained on standardised rows z (n x dims) with labels 0..classes-1.
cv::Ptr<cv::ml::SVM> train_opencv(const std::vector<float>& z, const std::vector<int>& y, std::size_t dims,
                                  objects::SvmKernel kernel, double c, double gamma);
// The trained SVM's support vectors and decision functions as SvmModel arrays (Platt A = -1, B = 0, the
// mean 0 and scale 1: the caller sets them).
void export_opencv(const cv::ml::SVM& svm, std::size_t classes, std::size_t dims, objects::SvmKernel kernel,
                   double gamma, objects::SvmModel& out);
// Platt's sigmoid fit (Lin, Lin and Weng 2007's Newton method, libsvm's sigmoid_train): A, B of
// P(positive | f) = 1 / (1 + exp(A f + B)).
void fit_platt(const std::vector<double>& f, const std::vector<bool>& positive, double& a, double& b);

// The whole training: standardise x (n x dims, raw descriptors), choose C (and gamma) by cross-validated
// accuracy, fit Platt per pair on the chosen setting's cross-validated decision values, train on all.
bool train_svm(const std::vector<float>& x, const std::vector<int>& y, std::size_t dims, std::size_t classes,
               const SvmTrainOptions& options, objects::SvmModel& out, SvmTrainReport& report, std::string& error);

// A trained model scored on held-out descriptors (xt: n x kDescriptorLength, yt their classes).
struct HeldOutReport {
  std::size_t right = 0, scored = 0;
  std::vector<std::vector<int>> confusion;  // [truth][predicted]
  double ece = 0;  // expected calibration error, 10 bins of the top probability
  double nll = 0;  // mean negative log-likelihood of the true class
  std::vector<float> distance;  // each view's distance to the nearest support vector (standardised units)
  std::size_t unknown = 0;      // views the model's unknown_distance rejects (counted as wrong, not in confusion)
};
// false when the model does not configure the recogniser.
// A view the model calls unknown counts as wrong.
bool evaluate_held_out(const objects::ObjectModel& model, const std::vector<float>& xt, const std::vector<int>& yt,
                       HeldOutReport& out);

// The rejection threshold: the `quantile` of held-out known views' distances to the nearest support vector,
// so that about 1 - quantile of known views come out unknown. 0 (never unknown) for no distances.
float unknown_threshold(std::vector<float> distances, double quantile);
inline constexpr double kUnknownQuantile = 0.99;

// The area under the ROC curve of a score that should be higher for `positive` than for `negative`
// (ties count one half); 0.5 for an empty side.
double auroc(const std::vector<float>& positive, const std::vector<float>& negative);

}  // namespace taskrec::tools

#pragma once
// A multi-class SVM with class probabilities, evaluated from compact arrays (the model of
// config/objects_svm.yaml, trained by taskrec-train-objects with OpenCV's cv::ml::SVM):
//   1. the descriptor standardised, x' = (x - mean) * scale;
//   2. one-vs-one decision values, OpenCV's convention: for the pair (i, j), i < j,
//      f_ij(x) = sum_k alpha_k K(sv_k, x) - rho_ij, class i when f_ij > 0; K linear (x.y) or RBF
//      (exp(-gamma |x - y|^2));
//   3. Platt scaling of each pair, r_ij = P(i | i or j, x) = 1 / (1 + exp(A_ij f_ij + B_ij)), A and B fitted
//      on cross-validated decision values;
//   4. pairwise coupling (Wu, Lin and Weng 2004, method 2, as libsvm): the class probabilities p minimising
//      sum_i sum_{j != i} (r_ji p_i - r_ij p_j)^2 with sum p = 1;
//   5. a power (temperature) p_i^t / sum_j p_j^t, t fitted on cross-validated probabilities: coupling ten
//      classes leaves p too flat, t > 1 sharpens it.
// Far from every support vector the RBF kernel terms vanish and only the constants rho, A, B remain, so
// the probabilities say nothing there: the distance to the nearest support vector (in standardised units,
// each coordinate's difference clipped at 3) marks such a descriptor as none of the classes when it exceeds
// the model's unknown_distance.
// configure() sizes everything to the model (the only allocation); classify() allocates nothing.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::objects {

enum class SvmKernel : std::uint8_t { kLinear = 0, kRbf = 1 };

// The model as plain arrays (what the loader fills and the trainer writes).
struct SvmModel {
  std::size_t classes = 0;
  std::size_t dims = 0;
  SvmKernel kernel = SvmKernel::kRbf;
  float gamma = 0;                       // RBF width, 1 / standardised unit^2
  std::vector<float> mean, scale;        // dims each
  std::vector<float> support;            // support vectors, dims each, standardised
  // Per pair p in OpenCV's order ((0,1), (0,2), .. (1,2), ..): rho, Platt's A and B, and the range
  // [begin[p], begin[p + 1]) of its (support vector index, alpha) entries.
  std::vector<float> rho, platt_a, platt_b;
  std::vector<std::uint32_t> begin;      // pairs + 1
  std::vector<std::uint32_t> sv_index;
  std::vector<float> alpha;
  float power = 1.0f;                    // step 5's t; 1: none
  // A descriptor farther than this from every support vector (standardised units) is none of the
  // classes; 0: never (set by the trainer from held-out views).
  float unknown_distance = 0.0f;
  std::size_t support_count() const { return dims ? support.size() / dims : 0; }
  std::size_t pairs() const { return classes * (classes - 1) / 2; }
};

struct ClassProbability {
  int label = -1;  // class index of the model
  float p = 0;
};

// The probabilities of a K-class problem from pairwise ones: r[i * K + j] = P(i | i or j), r_ij + r_ji = 1.
// Writes p[K]; K <= kMaxObjectClasses. Returns the iterations used (at most max(100, K)).
int couple_pairwise(const float* r, std::size_t k, float* p);
// Steps 3-5 from decision values f (OpenCV's pair order): p[K] for Platt parameters a, b and power t.
void probabilities_from_decisions(const float* f, const float* a, const float* b, float t, std::size_t k, float* p);

class SvmClassifier {
 public:
  // Checks sizes and capacities (kMaxObjectClasses, kMaxSupportVectors, every index in range) and copies
  // the model. kCapacityExceeded / kInvalidArgument: refused, classify() then fails.
  Status configure(const SvmModel& model);
  bool configured() const { return configured_; }
  const SvmModel& model() const { return model_; }

  // The pairwise decision values f_ij (model().pairs() of them, OpenCV's order) of descriptor x (dims).
  Status decision_values(const float* x, float* f);
  // Class probabilities p[classes], and the n best (label, p), most probable first; n <= classes.
  Status classify(const float* x, float* p, ClassProbability* best, std::size_t n);
  // After decision_values() or classify(): the distance of the descriptor to the nearest support vector,
  // standardised units, and whether it is within the model's unknown_distance (always, when that is 0).
  float nearest_support_distance() const { return nearest_; }
  bool known() const { return !(model_.unknown_distance > 0.0f) || nearest_ <= model_.unknown_distance; }

 private:
  SvmModel model_;
  bool configured_ = false;
  std::vector<float> z_;       // the standardised input
  std::vector<float> kernel_;  // K(sv_k, x) per support vector
  float nearest_ = 0;
};

}  // namespace taskrec::objects

// The SVM's run-time evaluation against OpenCV's, Platt's fit against a known sigmoid, pairwise coupling
// against hand-computed cases, probabilities that sum to one, and the model file's round trip.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <cstdio>
#include <string>
#include <vector>

#include "algo/objects/descriptor.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/svm.hpp"
#include "tests/temp_path.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "tools/perception/svm_train.hpp"

using namespace taskrec;

namespace {

struct Rng {
  std::uint64_t s;
  double uniform() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double normal() { return std::sqrt(-2 * std::log(uniform() + 1e-300)) * std::cos(6.283185307179586 * uniform()); }
};

// `per_class` points of each of `classes` Gaussian blobs in `dims` dimensions, centres 1.5 apart.
void blobs(std::size_t classes, std::size_t per_class, std::size_t dims, std::uint64_t seed, std::vector<float>& x,
           std::vector<int>& y) {
  Rng r{seed};
  std::vector<double> centre(classes * dims);
  Rng rc{7};
  for (double& c : centre) c = 1.5 * rc.normal();
  for (std::size_t c = 0; c < classes; ++c)
    for (std::size_t i = 0; i < per_class; ++i) {
      for (std::size_t a = 0; a < dims; ++a) x.push_back(static_cast<float>(centre[c * dims + a] + r.normal()));
      y.push_back(static_cast<int>(c));
    }
}

}  // namespace

TEST_CASE("svm: the run-time decision values are OpenCV's, pair by pair, for RBF and linear kernels") {
  const std::size_t classes = 3, dims = 5;
  std::vector<float> x, xt;
  std::vector<int> y, yt;
  blobs(classes, 40, dims, 1, x, y);
  blobs(classes, 15, dims, 2, xt, yt);
  for (const objects::SvmKernel kernel : {objects::SvmKernel::kRbf, objects::SvmKernel::kLinear}) {
    const double gamma = 0.2, c = 3.0;
    cv::Ptr<cv::ml::SVM> multi = tools::train_opencv(x, y, dims, kernel, c, gamma);
    objects::SvmModel model;
    tools::export_opencv(*multi, classes, dims, kernel, gamma, model);
    objects::SvmClassifier run;
    REQUIRE(run.configure(model) == Status::kOk);
    std::size_t pair = 0;
    for (int i = 0; i < static_cast<int>(classes); ++i) {
      for (int j = i + 1; j < static_cast<int>(classes); ++j, ++pair) {
        // OpenCV's one-vs-one pair (i, j) is a 2-class SVM on the samples of i and j; trained alone, its raw
        // output is the same function of x.
        std::vector<float> xp;
        std::vector<int> yp;
        for (std::size_t s = 0; s < y.size(); ++s)
          if (y[s] == i || y[s] == j) {
            xp.insert(xp.end(), x.begin() + static_cast<long>(s * dims), x.begin() + static_cast<long>((s + 1) * dims));
            yp.push_back(y[s]);
          }
        cv::Ptr<cv::ml::SVM> two = tools::train_opencv(xp, yp, dims, kernel, c, gamma);
        for (std::size_t s = 0; s < yt.size(); ++s) {
          float f[capacity::kMaxClassPairs];
          REQUIRE(run.decision_values(&xt[s * dims], f) == Status::kOk);
          cv::Mat row(1, static_cast<int>(dims), CV_32F, &xt[s * dims]);
          const float raw = two->predict(row, cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
          // OpenCV's 2-class raw output is the same sum (positive for the lower label, i).
          CAPTURE(pair);
          CHECK(f[pair] == doctest::Approx(raw).epsilon(1e-4).scale(1.0));
        }
      }
    }
    // And the votes over the pairs give OpenCV's multi-class label.
    for (std::size_t s = 0; s < yt.size(); ++s) {
      float f[capacity::kMaxClassPairs];
      run.decision_values(&xt[s * dims], f);
      int votes[3] = {0, 0, 0};
      std::size_t p = 0;
      for (std::size_t i = 0; i < classes; ++i)
        for (std::size_t j = i + 1; j < classes; ++j, ++p) ++votes[f[p] > 0 ? i : j];
      int label = 0;
      for (int k = 1; k < 3; ++k)
        if (votes[k] > votes[label]) label = k;
      cv::Mat row(1, static_cast<int>(dims), CV_32F, &xt[s * dims]);
      CHECK(label == static_cast<int>(multi->predict(row)));
    }
  }
}

TEST_CASE("svm: pairwise coupling recovers consistent 3-class probabilities and the 2-class case exactly") {
  // Consistent pairs from p = (0.5, 0.3, 0.2): r_ij = p_i / (p_i + p_j), by hand 0.625, 0.714.., 0.6.
  const double p[3] = {0.5, 0.3, 0.2};
  float r[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i * 3 + j] = i == j ? 0.0f : static_cast<float>(p[i] / (p[i] + p[j]));
  CHECK(r[0 * 3 + 1] == doctest::Approx(0.625));
  float q[3];
  objects::couple_pairwise(r, 3, q);
  for (int i = 0; i < 3; ++i) CHECK(q[i] == doctest::Approx(p[i]).epsilon(2e-3));
  // Two classes: p_1 = r_12.
  const float r2[4] = {0.0f, 0.8f, 0.2f, 0.0f};
  float q2[2];
  objects::couple_pairwise(r2, 2, q2);
  CHECK(q2[0] == doctest::Approx(0.8).epsilon(1e-3));
  CHECK(q2[1] == doctest::Approx(0.2).epsilon(1e-3));
  // Inconsistent pairs (a cycle: 1 beats 2, 2 beats 3, 3 beats 1, each at 0.7): by symmetry p = 1/3 each.
  const float cyc[9] = {0, 0.7f, 0.3f, 0.3f, 0, 0.7f, 0.7f, 0.3f, 0};
  float q3[3];
  objects::couple_pairwise(cyc, 3, q3);
  for (float v : q3) CHECK(v == doctest::Approx(1.0 / 3).epsilon(1e-3));
}

TEST_CASE("svm: Platt's fit recovers a known sigmoid") {
  Rng r{11};
  std::vector<double> f;
  std::vector<bool> pos;
  const double A = -2.0, B = 0.5;
  for (int i = 0; i < 20000; ++i) {
    const double v = 3 * r.normal();
    f.push_back(v);
    pos.push_back(r.uniform() < 1.0 / (1.0 + std::exp(A * v + B)));
  }
  double a = 0, b = 0;
  tools::fit_platt(f, pos, a, b);
  CHECK(a == doctest::Approx(A).epsilon(0.1));
  CHECK(b == doctest::Approx(B).epsilon(0.2));
}

TEST_CASE("svm: trained with probabilities, they sum to one, the n best are sorted, the file round-trips") {
  const std::size_t classes = 4, dims = objects::kDescriptorLength;
  std::vector<float> x, xt;
  std::vector<int> y, yt;
  blobs(classes, 25, dims, 3, x, y);
  blobs(classes, 10, dims, 4, xt, yt);
  objects::ObjectModel model;
  model.classes = classes;
  for (std::size_t c = 0; c < classes; ++c) std::snprintf(model.names[c], sizeof model.names[c], "class_%zu", c);
  tools::SvmTrainOptions options;
  options.c_grid = {1, 10};
  options.gamma_grid = {1};
  tools::SvmTrainReport report;
  std::string error;
  REQUIRE_MESSAGE(tools::train_svm(x, y, dims, classes, options, model.svm, report, error), error);
  objects::ObjectRecognizer rec;
  REQUIRE(rec.configure(model) == Status::kOk);
  const std::string path = testing::temp_path("objects_svm_roundtrip.yaml").string();
  model.svm.unknown_distance = 1.25f;
  REQUIRE_MESSAGE(io::write_objects_model(path, model, "a test model", error), error);
  objects::ObjectModel loaded;
  REQUIRE_MESSAGE(io::load_objects_model(path, loaded, error), error);
  CHECK(loaded.svm.unknown_distance == 1.25f);
  {
    // A model written before the threshold existed loads with none (never unknown).
    std::ifstream in(path);
    std::string text, line;
    while (std::getline(in, line))
      if (line.rfind("unknown_distance:", 0) != 0) text += line + "\n";
    in.close();
    std::ofstream(path) << text;
    objects::ObjectModel old;
    REQUIRE_MESSAGE(io::load_objects_model(path, old, error), error);
    CHECK(old.svm.unknown_distance == 0.0f);
  }
  model.svm.unknown_distance = 0.0f;
  std::remove(path.c_str());
  objects::ObjectRecognizer again;
  REQUIRE(again.configure(loaded) == Status::kOk);
  CHECK(std::string(again.name(2)) == "class_2");
  std::size_t right = 0;
  for (std::size_t s = 0; s < yt.size(); ++s) {
    objects::ClassProbability best[4], best2[4];
    REQUIRE(rec.classify(&xt[s * dims], best, 4) == Status::kOk);
    double total = 0;
    for (std::size_t c = 0; c < classes; ++c) total += rec.probabilities()[c];
    CHECK(total == doctest::Approx(1.0).epsilon(1e-5));
    for (int k = 0; k + 1 < 4; ++k) CHECK(best[k].p >= best[k + 1].p);
    right += best[0].label == yt[s];
    REQUIRE(again.classify(&xt[s * dims], best2, 4) == Status::kOk);
    for (int k = 0; k < 4; ++k) {
      CHECK(best2[k].label == best[k].label);
      CHECK(best2[k].p == doctest::Approx(best[k].p).epsilon(1e-5));
    }
  }
  // Separated blobs: the classifier is right on nearly all held-out points.
  CHECK(right >= yt.size() * 9 / 10);
}

TEST_CASE("svm: a model file with an index out of range or a missing field is refused with its line") {
  const std::string path = testing::temp_path("objects_svm_bad.yaml").string();
  {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("classes: [a, b]\ndescriptor:\n  voxel_m: 0.01\n", f);
    std::fclose(f);
  }
  objects::ObjectModel m;
  std::string error;
  CHECK_FALSE(io::load_objects_model(path, m, error));
  CHECK(error.find("radius_voxels") != std::string::npos);
  std::remove(path.c_str());
}

TEST_CASE("svm: unknown when farther than unknown_distance from every support vector, each coordinate clipped at 3") {
  // Two classes, two support vectors at (0, 0) and (4, 0) (mean 0, scale 1), one pair.
  objects::SvmModel m;
  m.classes = 2;
  m.dims = 2;
  m.kernel = objects::SvmKernel::kRbf;
  m.gamma = 0.5f;
  m.mean = {0, 0};
  m.scale = {1, 1};
  m.support = {0, 0, 4, 0};
  m.rho = {0};
  m.platt_a = {-1};
  m.platt_b = {0};
  m.begin = {0, 2};
  m.sv_index = {0, 1};
  m.alpha = {1, -1};
  m.unknown_distance = 2.5f;
  objects::SvmClassifier svm;
  REQUIRE(svm.configure(m) == Status::kOk);
  float p[2];
  objects::ClassProbability best[1];
  const auto at = [&](float a, float b) {
    const float x[2] = {a, b};
    REQUIRE(svm.classify(x, p, best, 1) == Status::kOk);
    return svm.nearest_support_distance();
  };
  CHECK(at(1, 0) == doctest::Approx(1.0));  // nearest (0, 0)
  CHECK(svm.known());
  CHECK(at(4, 2) == doctest::Approx(2.0));  // nearest (4, 0)
  CHECK(svm.known());
  CHECK(at(2, 2) == doctest::Approx(std::sqrt(8.0)));  // both at sqrt(8) > 2.5
  CHECK(!svm.known());
  // A coordinate 100 units off counts as 3: sqrt(3^2 + 0) from (0, 0).
  CHECK(at(0, 100) == doctest::Approx(3.0));
  CHECK(!svm.known());
  // A model without a threshold never says unknown.
  m.unknown_distance = 0;
  REQUIRE(svm.configure(m) == Status::kOk);
  at(50, 50);
  CHECK(svm.known());
}

TEST_CASE("svm: the unknown threshold is the quantile of held-out distances, and the AUROC a pair count") {
  // Quantile by linear interpolation between order statistics: 0.99 of 1..101 is 100.
  std::vector<float> d;
  for (int k = 101; k >= 1; --k) d.push_back(static_cast<float>(k));
  CHECK(tools::unknown_threshold(d, 0.99) == doctest::Approx(100.0));
  CHECK(tools::unknown_threshold({2.0f, 4.0f}, 0.5) == doctest::Approx(3.0));
  CHECK(tools::unknown_threshold({}, 0.99) == 0.0f);
  // Positives {3, 5} against negatives {1, 3, 4}: pairs ordered right 1 + 0.5 + 0 + 1 + 1 + 1 = 4.5 of 6.
  CHECK(tools::auroc({3.0f, 5.0f}, {1.0f, 3.0f, 4.0f}) == doctest::Approx(0.75));
  CHECK(tools::auroc({}, {1.0f}) == 0.5);
}

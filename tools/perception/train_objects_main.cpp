// taskrec-train-objects [--views N] [--test N] [--layouts L] [--kernel rbf|linear] [--seed S] [--out FILE]
// taskrec-train-objects --recordings DIR... [--config FILE] [--leave-out A,B] [--kernel rbf|linear] [--seed S]
//                       --out FILE
// The second form trains on the labelled object views of recordings (tools/perception/train_from_recordings.hpp).
// The first renders simulated views of the kitchen's ten objects (tools/perception/sim_views.hpp), segments them,
// describes the object's cluster, trains the SVM (cv::ml::SVM, C chosen by cross-validation, Platt scaling
// on cross-validated decision values), writes the model (config/objects_svm.yaml by default), and prints
// the held-out accuracy, the confusion matrix and the expected calibration error on other views.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "algo/objects/recognizer.hpp"
#include "hal/fake/kitchen.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "hal/common/excerpt.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/perception/sim_views.hpp"
#include "tools/perception/svm_train.hpp"
#include "tools/perception/train_from_recordings.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

namespace {

const char* kUsage =
    "usage: taskrec-train-objects [--views N] [--test N] [--layouts L] [--kernel rbf|linear] [--seed S] [--out FILE]\n"
    "  --views N   training views per object (default 120)    --test N  held-out views per object (default 40)\n"
    "  --layouts L camera placements 1-3 (default 3)            --out     default config/objects_svm.yaml\n"
    "usage: taskrec-train-objects --recordings DIR... [--config FILE] [--leave-out A,B] [--kernel rbf|linear]\n"
    "                             [--seed S] --out FILE\n"
    "  --recordings DIR...  recordings with objects.txt (docs/hal.md); no simulator\n"
    "  --config FILE        the runtime configuration whose Kinect and segmentation are used (default\n"
    "                       config/runtime.yaml)\n"
    "  --leave-out A,B      labels not taught, only scored: they should come out unknown (the open-set check)\n";

int bad(const std::string& what) {
  std::cerr << "taskrec-train-objects: " << what << "\n" << kUsage;
  return 2;
}

bool whole(const char* s, long lo, long hi, long& out) {
  unsigned long long v = 0;
  if (!taskrec::tools::parse_count(s, static_cast<unsigned long long>(lo), static_cast<unsigned long long>(hi), v))
    return false;
  out = static_cast<long>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace taskrec;
  long views = 120, test = 40, layouts = 3, seed = 1;
  std::string out = std::string(TASKREC_SOURCE_DIR) + "/config/objects_svm.yaml";
  tools::SvmTrainOptions options;
  tools::RecordingTrainOptions from;
  from.config = std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml";
  bool simulated_options = false, out_given = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool v = k + 1 < argc;
    if (a == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--recordings") {
      while (k + 1 < argc && std::strncmp(argv[k + 1], "--", 2) != 0) from.dirs.push_back(argv[++k]);
      if (from.dirs.empty()) return bad("--recordings needs at least one recording folder");
    } else if (a == "--config" && v) {
      from.config = argv[++k];
    } else if (a == "--leave-out" && v) {
      const std::string list = argv[++k];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t end = std::min(list.find(',', at), list.size());
        if (end == at) return bad("--leave-out takes names separated by commas");
        from.leave_out.push_back(list.substr(at, end - at));
        at = end + 1;
      }
    } else if (a == "--views" && v) {
      simulated_options = true;
      if (!whole(argv[++k], 5, 100000, views)) return bad("--views must be a whole number in [5, 100000]");
    } else if (a == "--test" && v) {
      simulated_options = true;
      if (!whole(argv[++k], 1, 100000, test)) return bad("--test must be a whole number in [1, 100000]");
    } else if (a == "--layouts" && v) {
      simulated_options = true;
      if (!whole(argv[++k], 1, 3, layouts)) return bad("--layouts must be 1, 2 or 3");
    } else if (a == "--seed" && v) {
      if (!whole(argv[++k], 0, 1L << 40, seed)) return bad("--seed must be a whole number");
    } else if (a == "--kernel" && v) {
      const std::string kname = argv[++k];
      if (kname != "rbf" && kname != "linear") return bad("--kernel must be rbf or linear");
      options.kernel = kname == "rbf" ? objects::SvmKernel::kRbf : objects::SvmKernel::kLinear;
    } else if (a == "--out" && v) {
      out = argv[++k];
      out_given = true;
    } else {
      return bad("unknown option or missing value `" + hal::excerpt(a) + "`");
    }
  }
  if (!from.dirs.empty()) {
    if (simulated_options) return bad("--views, --test and --layouts are for simulated views, not --recordings");
    if (!out_given) return bad("--recordings needs --out FILE (config/objects_svm.yaml is the simulated kitchen's model)");
    options.seed = static_cast<std::uint64_t>(seed);
    from.svm = options;
    from.out = out;
    return tools::train_objects_from_recordings(from, std::cout, std::cerr);
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::size_t classes = hal::sim::kKitchenObjects, dims = objects::kDescriptorLength;
  tools::ViewGenerator generator(static_cast<int>(layouts), static_cast<std::uint64_t>(seed));
  std::uint64_t rng_train = 0x1000 + static_cast<std::uint64_t>(seed), rng_test = 0x5eed0000ull + 977 * static_cast<std::uint64_t>(seed);
  std::vector<float> x, xt;
  std::vector<int> y, yt;
  std::vector<double> forward(classes, 0), up(classes, 0);
  std::vector<int> found(classes, 0), missed_train(classes, 0), missed_test(classes, 0);
  for (std::size_t c = 0; c < classes; ++c) {
    for (long i = 0; i < views; ++i) {
      const tools::ObjectView view = generator.render(static_cast<int>(c), rng_train);
      if (!view.found) {
        ++missed_train[c];
        continue;
      }
      x.insert(x.end(), view.descriptor, view.descriptor + dims);
      y.push_back(static_cast<int>(c));
      forward[c] += view.forward;
      up[c] += view.up;
      ++found[c];
    }
    for (long i = 0; i < test; ++i) {
      const tools::ObjectView view = generator.render(static_cast<int>(c), rng_test);
      if (!view.found) {
        ++missed_test[c];
        continue;
      }
      xt.insert(xt.end(), view.descriptor, view.descriptor + dims);
      yt.push_back(static_cast<int>(c));
    }
  }
  const auto t1 = clock::now();
  for (std::size_t c = 0; c < classes; ++c)
    if (found[c] < 5) return bad(std::string("too few training views of ") + hal::sim::kObjects[c].name + " were segmented");

  objects::ObjectModel model;
  model.classes = classes;
  for (std::size_t c = 0; c < classes; ++c) {
    std::strncpy(model.names[c], hal::sim::kObjects[c].name, capacity::kMaxNameLength - 1);
    model.centre_forward[c] = static_cast<float>(forward[c] / found[c]);
    model.centre_up[c] = static_cast<float>(up[c] / found[c]);
  }
  tools::SvmTrainReport report;
  std::string error;
  if (!tools::train_svm(x, y, dims, classes, options, model.svm, report, error)) {
    std::cerr << "taskrec-train-objects: " << error << "\n";
    return 1;
  }
  const auto t2 = clock::now();

  // Held-out views: accuracy (a view whose object was not segmented counts as wrong), confusion, ECE.
  tools::HeldOutReport held;
  if (!tools::evaluate_held_out(model, xt, yt, held)) {
    std::cerr << "taskrec-train-objects: the trained model does not configure\n";
    return 1;
  }
  // The unknown threshold from the same held-out views, then their score with it.
  model.svm.unknown_distance = tools::unknown_threshold(held.distance, tools::kUnknownQuantile);
  tools::HeldOutReport open;
  if (!tools::evaluate_held_out(model, xt, yt, open)) return 1;
  const std::size_t right = held.right;
  const double ece = held.ece;
  const auto& confusion = held.confusion;
  std::size_t missed = 0, total = yt.size();
  for (int m : missed_test) missed += static_cast<std::size_t>(m), total += static_cast<std::size_t>(m);
  const auto t3 = clock::now();

  std::string comment =
      "The object recogniser's model, written by taskrec-train-objects; do not edit by hand.\n"
      "Trained on " + std::to_string(y.size()) + " simulated views (" + std::to_string(views) +
      " per object, " + std::to_string(layouts) + " camera placements, random place and yaw on the table,\n"
      "Kinect noise and disparity quantisation), C = " + std::to_string(report.c) +
      ", 5-fold cross-validated accuracy " + std::to_string(report.cv_accuracy) + ".\n"
      "Held-out accuracy " + std::to_string(static_cast<double>(right) / static_cast<double>(total)) + " on " +
      std::to_string(total) + " other views, expected calibration error " + std::to_string(ece) + ".\n"
      "Read by firmware_like/io/objects_model_io.cpp (load_objects_model), evaluated by algo/objects/svm.cpp.";
  if (!io::write_objects_model(out, model, comment, error)) {
    std::cerr << "taskrec-train-objects: " << error << "\n";
    return 1;
  }
  const auto s = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf("views: %zu train (%d not segmented), %zu held-out (%zu not segmented); %zu support vectors\n", y.size(),
              [&] { int m = 0; for (int v : missed_train) m += v; return m; }(), total, missed,
              model.svm.support_count());
  std::printf("svm: %s kernel, C %g, gamma %g, 5-fold CV accuracy %.4f, probability power %.3f\n",
              options.kernel == objects::SvmKernel::kRbf ? "rbf" : "linear", report.c, report.gamma, report.cv_accuracy,
              report.power);
  std::printf("held-out accuracy: %.4f (%zu / %zu; views not segmented count as wrong)\n",
              static_cast<double>(right) / static_cast<double>(total), right, total);
  std::printf("unknown: distance to the nearest support vector above %.4g (the %.2f quantile of the held-out views'); "
              "with it %zu / %zu held-out views right, %zu called unknown\n",
              static_cast<double>(model.svm.unknown_distance), tools::kUnknownQuantile, open.right, open.scored, open.unknown);
  std::printf("expected calibration error (10 bins of the top probability): %.4f; mean NLL %.4f\n", ece,
              held.nll);
  std::printf("confusion (rows truth, columns predicted; last column not segmented):\n%16s", "");
  for (std::size_t c = 0; c < classes; ++c) std::printf(" %5.5s", hal::sim::kObjects[c].name);
  std::printf("  miss\n");
  for (std::size_t c = 0; c < classes; ++c) {
    std::printf("%16s", hal::sim::kObjects[c].name);
    for (std::size_t d = 0; d < classes; ++d) std::printf(" %5d", confusion[c][d]);
    std::printf(" %5d\n", missed_test[c]);
  }
  std::printf("centre offsets (forward, up) m:");
  for (std::size_t c = 0; c < classes; ++c) std::printf(" %s (%.3f, %.3f)", model.names[c], model.centre_forward[c], model.centre_up[c]);
  std::printf("\ntime: render+describe %.1f s, train %.1f s, evaluate %.2f s; wrote %s\n", s(t0, t1), s(t1, t2), s(t2, t3),
              out.c_str());
  return 0;
}

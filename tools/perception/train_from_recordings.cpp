#include "tools/perception/train_from_recordings.hpp"

#include <algorithm>
#include <cstring>
#include <ostream>
#include <stdexcept>

#include "algo/capacity.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "tools/perception/recording_views.hpp"

namespace taskrec::tools {

int train_objects_from_recordings(const RecordingTrainOptions& o, std::ostream& out, std::ostream& err) {
  const auto fail = [&](const std::string& what, int status) {
    err << "taskrec-train-objects: " << what << "\n";
    return status;
  };
  io::RuntimeConfig config;
  std::string error;
  if (!io::load_runtime_config(o.config, config, error)) return fail(error, 2);
  std::vector<LabelledView> views;
  try {
    views = views_from_recordings(o.dirs, config);
  } catch (const std::runtime_error& e) {
    return fail(e.what(), 2);
  }
  // The classes: the labels, in name order, so that the same recordings give the same model.
  std::vector<std::string> names;
  for (const auto& v : views) names.push_back(v.label);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  if (names.size() < 2) return fail("the recordings label " + std::to_string(names.size()) + " object, at least 2 are needed", 2);
  if (names.size() > capacity::kMaxObjectClasses) {
    return fail("the recordings label " + std::to_string(names.size()) + " objects, at most " +
                    std::to_string(capacity::kMaxObjectClasses) + " (kMaxObjectClasses)", 2);
  }
  const std::size_t classes = names.size(), dims = objects::kDescriptorLength;
  std::vector<std::size_t> count(classes, 0);
  std::vector<int> label(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    label[i] = static_cast<int>(std::lower_bound(names.begin(), names.end(), views[i].label) - names.begin());
    ++count[static_cast<std::size_t>(label[i])];
  }
  const std::size_t fewest = *std::min_element(count.begin(), count.end());
  for (std::size_t c = 0; c < classes; ++c) {
    if (count[c] < 2)
      return fail("`" + names[c] + "` has " + std::to_string(count[c]) + " labelled view, at least 2 are needed", 2);
  }
  SvmTrainOptions svm = o.svm;
  svm.folds = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(svm.folds), fewest));
  const bool hold = fewest >= kMinHeldOutViews && o.hold_every >= 2;
  std::vector<float> x, xt;
  std::vector<int> y, yt;
  std::vector<std::size_t> seen(classes, 0);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto c = static_cast<std::size_t>(label[i]);
    const bool test = hold && ++seen[c] % o.hold_every == 0;
    (test ? xt : x).insert((test ? xt : x).end(), views[i].descriptor, views[i].descriptor + dims);
    (test ? yt : y).push_back(label[i]);
  }
  objects::ObjectModel model;
  model.classes = classes;
  for (std::size_t c = 0; c < classes; ++c) std::strncpy(model.names[c], names[c].c_str(), capacity::kMaxNameLength - 1);
  SvmTrainReport report;
  HeldOutReport held;
  if (hold) {
    if (!train_svm(x, y, dims, classes, svm, model.svm, report, error)) return fail(error, 1);
    if (!evaluate_held_out(model, xt, yt, held)) return fail("the trained model does not configure", 1);
  }
  // The model written learns from every view.
  std::vector<float> xall = x;
  std::vector<int> yall = y;
  xall.insert(xall.end(), xt.begin(), xt.end());
  yall.insert(yall.end(), yt.begin(), yt.end());
  if (!train_svm(xall, yall, dims, classes, svm, model.svm, report, error)) return fail(error, 1);
  std::string comment = "The object recogniser's model, written by taskrec-train-objects --recordings; do not edit by "
                        "hand.\nTrained on " + std::to_string(yall.size()) + " labelled views of " +
                        std::to_string(classes) + " objects from " + std::to_string(o.dirs.size()) +
                        " recordings, C = " + std::to_string(report.c) + ".\n";
  if (hold) {
    comment += "Held-out accuracy " + std::to_string(static_cast<double>(held.right) / static_cast<double>(held.scored)) +
               " on " + std::to_string(held.scored) + " views (of a model trained without them), expected calibration error " +
               std::to_string(held.ece) + ".\n";
  }
  comment += "Read by firmware_like/io/objects_model_io.cpp (load_objects_model), evaluated by algo/objects/svm.cpp.";
  if (!io::write_objects_model(o.out, model, comment, error)) return fail(error, 1);
  out << "views: " << yall.size() << " from " << o.dirs.size() << " recordings;";
  for (std::size_t c = 0; c < classes; ++c) out << " " << names[c] << " " << count[c];
  out << "\nsvm: " << (svm.kernel == objects::SvmKernel::kRbf ? "rbf" : "linear") << " kernel, C " << report.c
      << ", gamma " << report.gamma << ", " << svm.folds << "-fold CV accuracy " << report.cv_accuracy << "; "
      << model.svm.support_count() << " support vectors\n";
  if (hold) {
    out << "held-out accuracy: " << static_cast<double>(held.right) / static_cast<double>(held.scored) << " ("
        << held.right << " / " << held.scored << ", every " << o.hold_every << "th view of each label, a model trained "
        << "without them); expected calibration error " << held.ece << "; mean NLL " << held.nll << "\n";
  } else {
    out << "held-out accuracy: not measured (a label has fewer than " << kMinHeldOutViews << " views)\n";
  }
  out << "wrote " << o.out << "\n";
  return 0;
}

}  // namespace taskrec::tools

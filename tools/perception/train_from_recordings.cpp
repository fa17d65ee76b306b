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
  // Views of the labels left out are scored only.
  std::vector<LabelledView> left;
  for (const std::string& name : o.leave_out) {
    if (std::none_of(views.begin(), views.end(), [&](const LabelledView& v) { return v.label == name; }))
      return fail("--leave-out: no view is labelled `" + name + "`", 2);
  }
  std::erase_if(views, [&](const LabelledView& v) {
    const bool out = std::find(o.leave_out.begin(), o.leave_out.end(), v.label) != o.leave_out.end();
    if (out) left.push_back(v);
    return out;
  });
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
  // Fold r holds out the views whose index among their label's is r modulo hold_every.
  std::vector<std::size_t> fold(views.size(), 0);
  {
    std::vector<std::size_t> seen(classes, 0);
    for (std::size_t i = 0; i < views.size(); ++i)
      fold[i] = hold ? seen[static_cast<std::size_t>(label[i])]++ % o.hold_every : 0;
  }
  const auto split = [&](std::size_t r, std::vector<float>& xr, std::vector<int>& yr, std::vector<float>& xh,
                         std::vector<int>& yh) {
    xr.clear(), yr.clear(), xh.clear(), yh.clear();
    for (std::size_t i = 0; i < views.size(); ++i) {
      const bool test = hold && fold[i] == r;
      (test ? xh : xr).insert((test ? xh : xr).end(), views[i].descriptor, views[i].descriptor + dims);
      (test ? yh : yr).push_back(label[i]);
    }
  };
  objects::ObjectModel model;
  model.classes = classes;
  for (std::size_t c = 0; c < classes; ++c) std::strncpy(model.names[c], names[c].c_str(), capacity::kMaxNameLength - 1);
  SvmTrainReport report;
  HeldOutReport held, open, strangers;
  std::vector<float> xl, x, xt, distances;
  std::vector<int> y, yt;
  for (const auto& v : left) xl.insert(xl.end(), v.descriptor, v.descriptor + dims);
  float threshold = 0.0f;
  if (hold) {
    // The threshold from every fold's held-out distances; the accuracy, the calibration and the
    // open-set figures from the last fold's model.
    for (std::size_t r = 0; r < o.hold_every; ++r) {
      split(r, x, y, xt, yt);
      if (!train_svm(x, y, dims, classes, svm, model.svm, report, error)) return fail(error, 1);
      model.svm.unknown_distance = 0.0f;
      if (!evaluate_held_out(model, xt, yt, held)) return fail("the trained model does not configure", 1);
      distances.insert(distances.end(), held.distance.begin(), held.distance.end());
    }
    threshold = unknown_threshold(distances, kUnknownQuantile);
    model.svm.unknown_distance = threshold;
    evaluate_held_out(model, xt, yt, open);
    // The left-out views against the held-out known ones: their labels are no class, so only the
    // distances and the unknown count mean something.
    evaluate_held_out(model, xl, std::vector<int>(left.size(), 0), strangers);
  }
  // The model written learns from every view.
  std::vector<float> xall, none_x;
  std::vector<int> yall, none_y;
  split(o.hold_every, xall, yall, none_x, none_y);  // every fold index is below hold_every: none held out
  if (!train_svm(xall, yall, dims, classes, svm, model.svm, report, error)) return fail(error, 1);
  model.svm.unknown_distance = threshold;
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
    out << "unknown: distance to the nearest support vector above " << threshold << " (the " << kUnknownQuantile
        << " quantile of the held-out views'); with it " << open.right << " / " << open.scored << " held-out views right, "
        << open.unknown << " called unknown (the threshold from the held-out views of all " << o.hold_every
        << " folds, " << distances.size() << " of them)\n";
    if (!left.empty()) {
      out << "left out:";
      for (const auto& name : o.leave_out) out << " " << name;
      out << "; " << strangers.unknown << " / " << strangers.scored << " of their views called unknown; AUROC of the "
          << "distance, left-out views against held-out known ones: " << auroc(strangers.distance, held.distance) << "\n";
    }
  } else {
    out << "held-out accuracy: not measured (a label has fewer than " << kMinHeldOutViews << " views); "
        << "unknown: never (no held-out views to set the threshold from)\n";
  }
  out << "wrote " << o.out << "\n";
  return 0;
}

}  // namespace taskrec::tools

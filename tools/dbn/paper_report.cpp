#include "tools/dbn/paper_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "firmware_like/events/step_event.hpp"
#include "tools/common/plot.hpp"

namespace taskrec::tools {

namespace {

long index_of(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : static_cast<long>(it - names.begin());
}

std::string figure_base(const PaperRun& run) { return run.experiment + "_" + dbn::to_string(run.engine); }

}  // namespace

PaperChecks paper_checks(const io::ModelConfig& cfg, const PaperRun& run) {
  const dbn::TaskModel& m = cfg.model;
  PaperChecks c;
  const long tea = index_of(m.task_names, "prepare_tea"), coffee = index_of(m.task_names, "prepare_coffee");
  if (run.experiment == "prepare_tea_1" && tea >= 0 && coffee >= 0) {
    bool box = false;
    c.min_tea_after_box = 1.0;
    for (const PaperSlice& s : run.slices) {
      box |= s.observed == "take tea_box";
      if (!box) c.tie_gap = std::max(c.tie_gap, std::fabs(s.task[tea] - s.task[coffee]));
      if (box) c.min_tea_after_box = std::min(c.min_tea_after_box, s.task[tea]);
      if (s.observed == "release cup") {
        const double thr = cfg.recognition.report_threshold;
        const long tb = m.find_subtask(index_of(m.action_names, "take"), index_of(m.object_names, "tea_box"));
        const long cb = m.find_subtask(index_of(m.action_names, "take"), index_of(m.object_names, "coffee_box"));
        c.next_has_both_boxes = tb >= 0 && cb >= 0 && s.next[tb] > thr && s.next[cb] > thr;
      }
    }
  }
  if (run.experiment == "prepare_tea_2" && tea >= 0) {
    c.min_tea_from_3 = 1.0;
    for (const PaperSlice& s : run.slices) {
      if (s.t == 3) c.tea_at_3 = s.task[tea];
      if (s.t >= 3) c.min_tea_from_3 = std::min(c.min_tea_from_3, s.task[tea]);
    }
  }
  if (run.experiment == "prepare_food") {
    for (const PaperSlice& s : run.slices) {
      if (s.observed == "take unknown") {
        c.corrected_label = s.corrected_object >= 0 ? m.object_names[s.corrected_object] : "unknown";
        c.corrected_p = s.corrected_object_p;
      }
    }
  }
  return c;
}

bool write_paper_report(const io::ModelConfig& cfg, const std::vector<PaperRun>& runs, const std::string& dir,
                        std::vector<std::string>& written, std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create the directory: " + ec.message();
    return false;
  }
  const dbn::TaskModel& m = cfg.model;
  const double thr = cfg.recognition.report_threshold;
  const auto experiments = paper_experiments();
  auto title_of = [&](const PaperRun& r) {
    for (const auto& e : experiments)
      if (e.name == r.experiment) return e.title;
    return r.experiment;
  };

  for (const PaperRun& run : runs) {
    const std::string engine = run.engine == dbn::Engine::kExact ? "exact" : "Boyen-Koller";
    // Task probability over the slices (the paper's Fig. 5 and 7).
    LineChart tasks;
    tasks.title = title_of(run) + ": task recognition (" + engine + ")";
    tasks.x_label = "time slice t";
    tasks.y_label = "p(task | observations)";
    tasks.x_min = 1;
    tasks.x_max = static_cast<double>(run.slices.size());
    tasks.hlines = {cfg.recognition.recognized_threshold};
    for (std::size_t i = 0; i < m.tasks(); ++i) {
      PlotSeries s{m.task_names[i], {}, {}, true};
      for (const PaperSlice& sl : run.slices) {
        s.x.push_back(static_cast<double>(sl.t));
        s.y.push_back(sl.task[i]);
      }
      tasks.series.push_back(std::move(s));
    }
    // The one-step predictions per slice (Fig. 6 and 8): every subtask predicted above the threshold.
    Heatmap pred;
    pred.title = title_of(run) + ": predicted next subtask (" + engine + ")";
    pred.x_label = "prediction made after slice t, for slice t+1 (probabilities below " + std::to_string(thr).substr(0, 4) +
                   " blank)";
    pred.hide_below = thr;
    for (const PaperSlice& sl : run.slices) pred.columns.push_back("t=" + std::to_string(sl.t));
    for (std::size_t s = 0; s < m.subtasks(); ++s) {
      bool shown = false;
      for (const PaperSlice& sl : run.slices) shown |= sl.next[s] > thr;
      if (!shown) continue;
      pred.rows.push_back(m.subtask_name(s));
      std::vector<double> row;
      for (const PaperSlice& sl : run.slices) row.push_back(sl.next[s]);
      pred.values.push_back(std::move(row));
    }
    const std::string base = dir + "/" + figure_base(run);
    for (const auto& [path, img] : {std::pair{base + "_tasks.png", draw(tasks)},
                                    std::pair{base + "_prediction.png", draw(pred)}}) {
      if (!write_png(path, img, error)) return false;
      written.push_back(path);
    }
    if (run.experiment == "prepare_food") {
      // Object probabilities before and after correction at the unknown step (Fig. 9).
      for (const PaperSlice& sl : run.slices) {
        if (sl.observed != "take unknown") continue;
        BarChart bars;
        bars.title = "Prepare Food, t=" + std::to_string(sl.t) + ": object correction (" + engine + ")";
        bars.y_label = "p(object)";
        bars.group_names = {"classifier output (unknown object)", "after correction by the prediction"};
        bars.values.assign(2, {});
        for (std::size_t o = 1; o < m.objects(); ++o) {
          bars.categories.push_back(m.object_names[o]);
          bars.values[0].push_back(sl.objects_before[o]);
          bars.values[1].push_back(sl.objects_after[o]);
        }
        const std::string path = base + "_correction.png";
        if (!write_png(path, draw(bars), error)) return false;
        written.push_back(path);
      }
    }
  }

  // summary.json
  std::vector<char> buffer(std::size_t{1} << 22);
  events::JsonWriter w(buffer.data(), buffer.size());
  w.begin_object();
  w.key("model");
  w.string(cfg.path);
  w.key("recognized_threshold");
  w.number(cfg.recognition.recognized_threshold);
  w.key("report_threshold");
  w.number(thr);
  w.key("runs");
  w.begin_array();
  for (const PaperRun& run : runs) {
    const PaperChecks c = paper_checks(cfg, run);
    w.begin_object();
    w.key("experiment");
    w.string(run.experiment);
    w.key("engine");
    w.string(dbn::to_string(run.engine));
    w.key("checks");
    w.begin_object();
    if (run.experiment == "prepare_tea_1") {
      w.key("tie_gap_before_tea_box");
      w.number(c.tie_gap);
      w.key("min_p_tea_from_tea_box");
      w.number(c.min_tea_after_box);
      w.key("next_after_release_cup_lists_both_boxes");
      w.boolean(c.next_has_both_boxes);
    } else if (run.experiment == "prepare_tea_2") {
      w.key("p_tea_at_t3");
      w.number(c.tea_at_3);
      w.key("min_p_tea_from_t3");
      w.number(c.min_tea_from_3);
    } else {
      w.key("corrected_object");
      w.string(c.corrected_label);
      w.key("corrected_p");
      w.number(c.corrected_p);
    }
    w.end_object();
    w.key("slices");
    w.begin_array();
    for (const PaperSlice& sl : run.slices) {
      w.begin_object();
      w.key("t");
      w.integer(static_cast<long long>(sl.t));
      w.key("observed");
      w.string(sl.observed);
      w.key("task");
      w.begin_object();
      for (std::size_t i = 0; i < m.tasks(); ++i) {
        w.key(m.task_names[i]);
        w.number(sl.task[i]);
      }
      w.end_object();
      w.key("next");
      events::write_subtask_list(w, m, sl.next.data(), thr);
      w.key("corrected_object");
      w.begin_object();
      w.key("label");
      w.string(sl.corrected_object >= 0 ? m.object_names[sl.corrected_object] : "unknown");
      w.key("p");
      w.number(sl.corrected_object_p);
      w.end_object();
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.end_object();
  const std::string path = dir + "/summary.json";
  std::ofstream out(path);
  out << w.view() << "\n";
  if (!out || w.overflowed()) {
    error = path + ": cannot write the summary";
    return false;
  }
  written.push_back(path);
  return true;
}

}  // namespace taskrec::tools

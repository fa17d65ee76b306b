#include "tools/plot/events_plot.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "hal/common/raw_file.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/common/plot.hpp"

namespace taskrec::tools {

namespace {

struct Step {
  double t = 0;
  std::vector<std::pair<std::string, double>> task;  // in the event's order
  std::vector<std::pair<std::string, double>> next;
  std::string observed;
};

struct StageRow {
  std::string name;
  double p50_ms = 0, p99_ms = 0, budget_ms = 0;
};

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw PlotInputError(where + ": " + what); }

double number_at(const JsonValue& v, const std::string& key, const std::string& where) {
  const JsonValue* x = v.find(key);
  if (!x || !x->is_number()) fail(where, "field `" + key + "` missing or not a number");
  return x->number;
}

Step read_step(const JsonValue& v, const std::string& where) {
  Step s;
  s.t = number_at(v, "t", where);
  const JsonValue* task = v.find("task");
  if (!task || !task->is_object() || task->object.empty()) fail(where, "step event without a `task` object");
  for (const auto& [name, p] : task->object) {
    if (!p.is_number()) fail(where, "task `" + name + "`: probability is not a number");
    s.task.emplace_back(name, p.number);
  }
  const JsonValue* next = v.find("next");
  if (!next || !next->is_array()) fail(where, "step event without a `next` array");
  for (const auto& n : next->array) {
    const JsonValue* name = n.find("subtask");
    const JsonValue* p = n.find("p");
    if (!name || !name->is_string() || !p || !p->is_number()) fail(where, "`next` entry without subtask and p");
    s.next.emplace_back(name->string, p->number);
  }
  if (const JsonValue* o = v.find("observed"); o && o->is_object()) {
    const JsonValue* a = o->find("action");
    const JsonValue* b = o->find("object");
    s.observed = (a && a->is_string() ? a->string : std::string("?")) + " " +
                 (b && b->is_string() ? b->string : std::string("-"));
  }
  return s;
}

std::vector<StageRow> read_stages(const JsonValue& v, const std::string& where) {
  std::vector<StageRow> rows;
  const JsonValue* stages = v.find("stages");
  if (!stages || !stages->is_object()) fail(where, "stats event without a `stages` object");
  for (const auto& [name, s] : stages->object) {
    const JsonValue* enabled = s.find("enabled");
    if (enabled && enabled->kind == JsonValue::Kind::kBool && !enabled->boolean) continue;
    rows.push_back({name, number_at(s, "p50_us", where + " stage " + name) / 1000.0,
                    number_at(s, "p99_us", where + " stage " + name) / 1000.0,
                    number_at(s, "budget_us", where + " stage " + name) / 1000.0});
  }
  if (const JsonValue* c = v.find("cycle_us"); c && c->is_object()) {
    rows.push_back({"cycle", number_at(*c, "p50", where + " cycle_us") / 1000.0,
                    number_at(*c, "p99", where + " cycle_us") / 1000.0, 0.0});
  }
  return rows;
}

double nice_tick(double range, int ticks) {
  const double raw = range / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10 * mag;
}

}  // namespace

EventPlotsReport plot_events(const std::string& events_path, const std::string& out_dir) {
  std::string text, read_error;
  if (hal::read_whole_file(events_path, hal::kMaxTextFileBytes, text, read_error) != hal::HalStatus::kOk)
    throw PlotInputError(read_error);
  std::istringstream in(text);
  EventPlotsReport report;
  std::vector<Step> steps;
  std::vector<StageRow> stages;
  std::map<std::string, std::size_t> others;
  std::string line;
  while (std::getline(in, line)) {
    ++report.lines;
    const std::string where = events_path + ":" + std::to_string(report.lines);
    if (line.empty()) fail(where, "empty line (one JSON object per line expected)");
    JsonValue v;
    try {
      v = parse_json(line);
    } catch (const JsonError& e) {
      fail(where, e.what());
    }
    const JsonValue* type = v.is_object() ? v.find("type") : nullptr;
    if (!type || !type->is_string()) fail(where, "not an event (a JSON object with a string `type`)");
    if (type->string == "step") {
      steps.push_back(read_step(v, where));
    } else if (type->string == "stats") {
      stages = read_stages(v, where);
      report.stats = true;
    } else {
      ++others[type->string];
    }
  }
  report.steps = steps.size();
  report.other_types.assign(others.begin(), others.end());
  if (steps.empty() && !report.stats) throw PlotInputError(events_path + ": no step and no stats event to plot");

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw PlotOutputError(out_dir + ": cannot create the folder: " + ec.message());
  std::string error;
  const auto write = [&](const std::string& name, const cv::Mat& image) {
    const std::string path = (std::filesystem::path(out_dir) / name).string();
    if (!write_png(path, image, error)) throw PlotOutputError(error);
    report.written.push_back(path);
  };

  if (!steps.empty()) {
    LineChart chart;
    chart.title = "Task probability per slice";
    chart.x_label = "slice t";
    chart.y_label = "P(task | observations)";
    chart.x_min = 0;
    chart.x_max = steps.back().t + 1;
    chart.x_tick = nice_tick(chart.x_max, 10);
    chart.y_tick = 0.1;
    for (std::size_t k = 0; k < steps.front().task.size(); ++k) {
      PlotSeries s;
      s.name = steps.front().task[k].first;
      for (const Step& st : steps) {
        if (k >= st.task.size() || st.task[k].first != s.name) {
          throw PlotInputError(events_path + ": step t=" + std::to_string(static_cast<long>(st.t)) +
                               " lists other tasks than the first step");
        }
        s.x.push_back(st.t);
        s.y.push_back(st.task[k].second);
      }
      chart.series.push_back(std::move(s));
    }
    write("task_probability.png", draw(chart));

    // Rows: every subtask ever predicted, in order of first appearance; columns: the slices.
    Heatmap heat;
    heat.title = "Predicted next subtask after each slice t (P of each)";
    heat.x_label = "slice";
    for (const Step& st : steps) {
      for (const auto& [name, p] : st.next) {
        if (std::find(heat.rows.begin(), heat.rows.end(), name) == heat.rows.end()) heat.rows.push_back(name);
      }
    }
    heat.values.assign(heat.rows.size(), std::vector<double>(steps.size(), 0.0));
    for (std::size_t c = 0; c < steps.size(); ++c) {
      heat.columns.push_back(std::to_string(static_cast<long>(steps[c].t)));
      for (const auto& [name, p] : steps[c].next) {
        const auto r = static_cast<std::size_t>(std::find(heat.rows.begin(), heat.rows.end(), name) - heat.rows.begin());
        heat.values[r][c] = p;
      }
    }
    heat.hide_below = 0.005;
    if (!heat.rows.empty()) write("predicted_subtasks.png", draw(heat));
  }

  if (!stages.empty()) {
    BarChart bars;
    bars.title = "Stage timing (ms): median, p99 and budget";
    bars.y_label = "ms";
    bars.group_names = {"p50", "p99", "budget"};
    bars.values.assign(3, {});
    double top = 0;
    for (const StageRow& r : stages) {
      bars.categories.push_back(r.name);
      bars.values[0].push_back(r.p50_ms);
      bars.values[1].push_back(r.p99_ms);
      bars.values[2].push_back(r.budget_ms);
      top = std::max({top, r.p50_ms, r.p99_ms, r.budget_ms});
    }
    bars.y_tick = nice_tick(top > 0 ? top : 1.0, 8);
    bars.y_max = std::ceil((top > 0 ? top : 1.0) / bars.y_tick) * bars.y_tick;
    write("stage_timing.png", draw(bars));
  }
  return report;
}

}  // namespace taskrec::tools

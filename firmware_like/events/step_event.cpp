#include "firmware_like/events/step_event.hpp"

#include <array>
#include <utility>

#include "algo/capacity.hpp"

namespace taskrec::events {

namespace {

std::string_view label(const std::vector<std::string>& names, long index) {
  return index < 0 ? std::string_view("unknown") : std::string_view(names[static_cast<std::size_t>(index)]);
}

void write_subtask_name(JsonWriter& w, const dbn::TaskModel& m, std::size_t s) {
  if (s == m.nothing) {
    w.string("nothing");
    return;
  }
  // "action object" without building a std::string.
  std::array<char, 2 * capacity::kMaxNameLength + 2> name{};
  const std::string& a = m.action_names[m.subtask_action[s]];
  const std::string& o = m.object_names[m.subtask_object[s]];
  std::size_t n = 0;
  for (char c : a) if (n + 1 < name.size()) name[n++] = c;
  if (n + 1 < name.size()) name[n++] = ' ';
  for (char c : o) if (n + 1 < name.size()) name[n++] = c;
  w.string(std::string_view(name.data(), n));
}

void write_observed(JsonWriter& w, const dbn::TaskModel& m, const dbn::StepReport& r) {
  w.key("observed");
  w.begin_object();
  w.key("action");
  w.string(label(m.action_names, r.observed_action));
  w.key("object");
  w.string(label(m.object_names, r.observed_object));
  w.end_object();
}

}  // namespace

void write_subtask_list(JsonWriter& w, const dbn::TaskModel& m, const double* p, double threshold) {
  // Top entries by insertion into a fixed array, most probable first; ties keep vocabulary order.
  std::array<std::pair<double, std::uint32_t>, capacity::kMaxReportedSubtasks> top{};
  std::size_t n = 0;
  for (std::size_t s = 0; s < m.subtasks(); ++s) {
    if (!(p[s] > threshold)) continue;
    std::size_t k = n < top.size() ? n++ : top.size();
    if (k == top.size()) {
      if (!(p[s] > top[k - 1].first)) continue;
      --k;
    }
    while (k > 0 && top[k - 1].first < p[s]) {
      top[k] = top[k - 1];
      --k;
    }
    top[k] = {p[s], static_cast<std::uint32_t>(s)};
  }
  w.begin_array();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t s = top[k].second;
    w.begin_object();
    w.key("subtask");
    write_subtask_name(w, m, s);
    w.key("action");
    w.string(m.action_names[m.subtask_action[s]]);
    w.key("object");
    w.string(m.object_names[m.subtask_object[s]]);
    w.key("p");
    w.number(top[k].first);
    w.end_object();
  }
  w.end_array();
}

bool write_step_event(JsonWriter& w, const dbn::TaskRecognizer& rec, const dbn::StepReport& r, long long seq) {
  const dbn::TaskModel& m = rec.model();
  if (r.status != Status::kOk) return false;
  w.begin_object();
  w.key("type");
  w.string(r.accepted ? "step" : "skip");
  if (seq >= 0) {
    w.key("seq");
    w.integer(seq);
  }
  w.key("t");
  w.integer(static_cast<long long>(r.t));
  write_observed(w, m, r);
  if (!r.accepted) {
    w.end_object();
    return true;
  }
  const auto& f = rec.filter();
  w.key("task");
  w.begin_object();
  const auto tasks = f.task_belief();
  for (std::size_t i = 0; i < m.tasks(); ++i) {
    w.key(m.task_names[i]);
    w.number(tasks[i]);
  }
  w.end_object();
  w.key("recognized");
  if (r.recognized < 0) {
    w.null();
  } else {
    w.string(m.task_names[static_cast<std::size_t>(r.recognized)]);
  }
  const double threshold = rec.options().report_threshold;
  w.key("subtask");
  write_subtask_list(w, m, f.subtask_belief().data(), threshold);
  w.key("next");
  write_subtask_list(w, m, f.predicted_subtasks().data(), threshold);
  w.key("corrected");
  w.begin_object();
  for (int k = 0; k < 2; ++k) {
    const dbn::Corrected& c = k == 0 ? r.corrected_action : r.corrected_object;
    w.key(k == 0 ? "action" : "object");
    w.begin_object();
    w.key("label");
    w.string(label(k == 0 ? m.action_names : m.object_names, c.label));
    w.key("p");
    w.number(c.p);
    w.end_object();
  }
  w.end_object();
  w.key("inconsistent");
  w.boolean(r.update.inconsistent);
  w.key("evidence_p");
  w.number(r.update.evidence_probability);
  w.key("log_likelihood");
  w.number(f.log_likelihood());
  w.key("surprise");
  w.number(r.surprise);
  w.key("deviation");
  w.boolean(r.deviation);
  w.key("unknown");
  w.number(m.unknown >= 0 ? tasks[static_cast<std::size_t>(m.unknown)] : 0.0);
  w.end_object();
  return true;
}

}  // namespace taskrec::events

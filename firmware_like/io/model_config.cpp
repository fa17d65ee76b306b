#include "firmware_like/io/model_config.hpp"

#include <cerrno>
#include <cstdlib>
#include <sstream>

#include "algo/capacity.hpp"
#include "firmware_like/io/yaml_fields.hpp"

namespace taskrec::io {

long find_name(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return static_cast<long>(k);
  }
  return -1;
}

bool parse_step_labels(const dbn::TaskModel& model, const std::string& step, long& action, long& object,
                       std::string& error) {
  std::istringstream in(step);
  std::string a, o, extra;
  in >> a >> o >> extra;
  if (a == "nothing" && o.empty()) {
    action = object = 0;
    return true;
  }
  if (a.empty() || o.empty() || !extra.empty()) {
    error = "a step is `action object`, found `" + step + "`";
    return false;
  }
  action = find_name(model.action_names, a);
  object = find_name(model.object_names, o);
  if (action < 0) {
    error = "unknown action `" + a + "`";
    return false;
  }
  if (object < 0) {
    error = "unknown object `" + o + "`";
    return false;
  }
  return true;
}

namespace {

bool read_names(YamlFields& c, const YamlNode& root, const std::string& key, std::size_t capacity,
                std::vector<std::string>& names) {
  const YamlNode* n = root.find(key);
  if (!n) return c.fail(root.line, "missing field `" + key + "`");
  if (!n->is_sequence() || n->items.empty()) return c.fail(n->line, "`" + key + "` must be a non-empty list");
  for (const YamlNode& item : n->items) {
    if (!item.is_scalar() || item.scalar.empty() || item.scalar.find(' ') != std::string::npos) {
      return c.fail(item.line, "`" + key + "` entries are single words");
    }
    if (item.scalar == "none" || item.scalar == "nothing" || item.scalar == "unknown") {
      return c.fail(item.line, "`" + item.scalar + "` is reserved and cannot be listed in `" + key + "`");
    }
    if (item.scalar.size() > capacity::kMaxNameLength) {
      return c.fail(item.line, "name `" + item.scalar + "` longer than kMaxNameLength");
    }
    if (find_name(names, item.scalar) >= 0) return c.fail(item.line, "duplicate name `" + item.scalar + "` in `" + key + "`");
    names.push_back(item.scalar);
  }
  if (names.size() > capacity) {
    return c.fail(n->line, "`" + key + "` has " + std::to_string(names.size()) + " entries, more than the capacity " +
                               std::to_string(capacity));
  }
  return true;
}

}  // namespace

bool model_from_yaml(const YamlNode& root, const std::string& file, ModelConfig& out, std::string& error) {
  YamlFields c(file, error);
  out = ModelConfig{};
  out.path = file;
  if (!root.is_map()) return c.fail(root.line, "a model file is a mapping");
  dbn::TaskModel& m = out.model;
  m.object_names = {"none"};
  m.action_names = {"none"};
  if (!read_names(c, root, "objects", capacity::kMaxObjects, m.object_names)) return false;
  if (!read_names(c, root, "actions", capacity::kMaxActions, m.action_names)) return false;
  if (!read_names(c, root, "tasks", capacity::kMaxTasks, m.task_names)) return false;

  const YamlNode* model = root.find("model");
  if (model && !c.mapping(*model, "model",
                          {"alpha", "task_switching", "switch_rate", "storage", "precision", "object_confusion",
                           "action_confusion", "object_outputs", "action_outputs", "smoothing", "backoff_scale",
                           "global_share", "restart_rate", "unknown_prior", "order", "context_scale"})) {
    return false;
  }
  if (!c.number(model, "alpha", 1e-300, 1e6, out.learn.alpha)) return false;
  if (!c.number(model, "object_confusion", 0.0, 0.999999, out.learn.object_confusion)) return false;
  if (!c.number(model, "action_confusion", 0.0, 0.999999, out.learn.action_confusion)) return false;
  if (const YamlNode* ts = model ? model->find("task_switching") : nullptr) {
    if (ts->scalar == "per_subtask") out.learn.task_switching = dbn::TaskSwitching::kPerSubtask;
    else if (ts->scalar == "pooled") out.learn.task_switching = dbn::TaskSwitching::kPooled;
    else if (ts->scalar == "fixed") out.learn.task_switching = dbn::TaskSwitching::kFixed;
    else return c.fail(ts->line, "`task_switching` is per_subtask, pooled or fixed, found `" + ts->scalar + "`");
  }
  if (!c.number(model, "switch_rate", 0.0, 0.999999, out.learn.switch_rate)) return false;
  if (const YamlNode* sm = model ? model->find("smoothing") : nullptr) {
    if (sm->scalar == "witten_bell") out.learn.smoothing = dbn::Smoothing::kWittenBell;
    else if (sm->scalar == "deleted_interpolation") out.learn.smoothing = dbn::Smoothing::kDeletedInterpolation;
    else if (sm->scalar == "add_alpha") out.learn.smoothing = dbn::Smoothing::kAddAlpha;
    else return c.fail(sm->line, "`smoothing` is witten_bell, deleted_interpolation or add_alpha, found `" + sm->scalar + "`");
  }
  if (!c.number(model, "backoff_scale", 1e-9, 1e9, out.learn.backoff_scale)) return false;
  if (!c.number(model, "global_share", 0.0, 1.0, out.learn.global_share)) return false;
  if (!c.number(model, "restart_rate", 0.0, 0.999999, out.learn.restart_rate)) return false;
  if (!c.number(model, "unknown_prior", 0.0, 0.999999, out.learn.unknown_prior)) return false;
  double order = out.learn.order;
  if (!c.number(model, "order", 1.0, 2.0, order)) return false;
  if (order != 1.0 && order != 2.0) return c.fail(model->find("order")->line, "`order` is 1 or 2");
  out.learn.order = static_cast<unsigned>(order);
  if (out.learn.order == 2 && out.learn.smoothing == dbn::Smoothing::kAddAlpha) {
    return c.fail(model->find("order")->line, "`order: 2` needs a back-off `smoothing`");
  }
  if (!c.number(model, "context_scale", 1e-9, 1e9, out.learn.context_scale)) return false;
  if (out.learn.task_switching == dbn::TaskSwitching::kFixed && !(model && model->find("switch_rate"))) {
    return c.fail(model->line, "`task_switching: fixed` needs `switch_rate`");
  }
  if (const YamlNode* st = model ? model->find("storage") : nullptr) {
    if (st->scalar == "auto") out.storage = StorageSetting::kAuto;
    else if (st->scalar == "dense") out.storage = StorageSetting::kDense;
    else if (st->scalar == "sparse") out.storage = StorageSetting::kSparse;
    else return c.fail(st->line, "`storage` is auto, dense or sparse, found `" + st->scalar + "`");
  }
  const YamlNode* precision = model ? model->find("precision") : nullptr;
  if (precision) {
    if (precision->scalar == "auto") out.precision = PrecisionSetting::kAuto;
    else if (precision->scalar == "double") out.precision = PrecisionSetting::kDouble;
    else if (precision->scalar == "single") out.precision = PrecisionSetting::kSingle;
    else return c.fail(precision->line, "`precision` is auto, double or single, found `" + precision->scalar + "`");
  }
  const YamlNode* rec = root.find("recognition");
  if (rec && !c.mapping(*rec, "recognition",
                        {"engine", "recognized_threshold", "report_threshold", "correction_floor", "evidence_floor",
                         "prediction_steps", "deviation_threshold"})) {
    return false;
  }
  auto& ro = out.recognition;
  if (const YamlNode* e = rec ? rec->find("engine") : nullptr) {
    if (e->scalar == "exact") ro.engine = dbn::Engine::kExact;
    else if (e->scalar == "bk") ro.engine = dbn::Engine::kBoyenKoller;
    else return c.fail(e->line, "`engine` is exact or bk, found `" + e->scalar + "`");
  }
  if (!c.number(rec, "recognized_threshold", 0.0, 1.0, ro.recognized_threshold)) return false;
  if (!c.number(rec, "report_threshold", 0.0, 1.0, ro.report_threshold)) return false;
  if (!c.number(rec, "correction_floor", 0.0, 1.0, ro.correction_floor)) return false;
  if (!c.number(rec, "evidence_floor", 1e-300, 1.0, ro.filter.evidence_floor)) return false;
  if (!c.number(rec, "deviation_threshold", 0.0, 1e6, ro.deviation_threshold)) return false;
  if (!c.count(rec, "prediction_steps", 1, static_cast<long long>(capacity::kMaxPredictionSteps), out.prediction_steps)) {
    return false;
  }

  // Subtasks: `nothing` first, then every (action, object) pair in order of first appearance.
  m.subtask_action = {0};
  m.subtask_object = {0};
  m.nothing = 0;
  const YamlNode* seqs = root.find("sequences");
  if (!seqs) return c.fail(root.line, "missing field `sequences`");
  if (!seqs->is_sequence() || seqs->items.empty()) return c.fail(seqs->line, "`sequences` must be a non-empty list");
  for (const YamlNode& item : seqs->items) {
    if (!item.is_map()) return c.fail(item.line, "a sequence is a mapping with `name`, `task` and `steps`");
    NamedSequence ns;
    ns.line = item.line;
    const YamlNode* name = item.find("name");
    const YamlNode* task = item.find("task");
    const YamlNode* steps = item.find("steps");
    if (!name) return c.fail(item.line, "sequence: missing field `name`");
    if (!task) return c.fail(item.line, "sequence `" + name->scalar + "`: missing field `task`");
    if (!steps) return c.fail(item.line, "sequence `" + name->scalar + "`: missing field `steps`");
    ns.name = name->scalar;
    for (const NamedSequence& other : out.sequences) {
      if (other.name == ns.name) {
        return c.fail(name->line, "duplicate sequence name `" + ns.name + "` (first at line " +
                                      std::to_string(other.line) + ")");
      }
    }
    const long t = find_name(m.task_names, task->scalar);
    if (t < 0) return c.fail(task->line, "unknown task `" + task->scalar + "`");
    ns.sequence.task = static_cast<std::size_t>(t);
    if (!steps->is_sequence() || steps->items.empty()) {
      return c.fail(steps->line, "sequence `" + ns.name + "`: empty sequence (`steps` needs at least one step)");
    }
    long previous = -1;
    for (const YamlNode& step : steps->items) {
      long a = 0, o = 0;
      std::string what;
      if (!step.is_scalar() || !parse_step_labels(m, step.scalar, a, o, what)) {
        return c.fail(step.line, "sequence `" + ns.name + "`: " + (step.is_scalar() ? what : "a step is `action object`"));
      }
      if (a == 0 && o == 0) {
        return c.fail(step.line, "sequence `" + ns.name + "`: `nothing` is appended by the loader, do not list it");
      }
      long s = m.find_subtask(static_cast<std::size_t>(a), static_cast<std::size_t>(o));
      if (s < 0) {
        if (m.subtask_action.size() >= capacity::kMaxSubtasks) {
          return c.fail(step.line, "more distinct subtasks than kMaxSubtasks " + std::to_string(capacity::kMaxSubtasks));
        }
        m.subtask_action.push_back(static_cast<std::uint16_t>(a));
        m.subtask_object.push_back(static_cast<std::uint16_t>(o));
        s = static_cast<long>(m.subtask_action.size() - 1);
      }
      if (s == previous) {
        return c.fail(step.line, "sequence `" + ns.name + "`: `" + step.scalar +
                                     "` repeats the step before it (no subtask may repeat in adjacent slices)");
      }
      previous = s;
      ns.sequence.subtasks.push_back(static_cast<std::uint32_t>(s));
    }
    ns.sequence.subtasks.push_back(static_cast<std::uint32_t>(m.nothing));
    out.sequences.push_back(std::move(ns));
  }
  for (const auto& [key, value] : root.map) {
    static const char* known[] = {"objects", "actions", "tasks", "model", "recognition", "sequences"};
    bool ok = false;
    for (const char* k : known) ok |= key == k;
    if (!ok) return c.fail(value.line, "unknown field `" + key + "`");
  }

  std::vector<dbn::TrainingSequence> training;
  training.reserve(out.sequences.size());
  for (const NamedSequence& ns : out.sequences) training.push_back(ns.sequence);
  std::string detail;
  if (Status st = dbn::learn_by_counting(training, out.learn, m, &detail); st != Status::kOk) {
    return c.fail(seqs->line, std::string("the model cannot be learned: ") + to_string(st) + ": " + detail);
  }
  // Observation channels learned from labelled classifier outputs, where the file gives them.
  for (const char* key : {"object_outputs", "action_outputs"}) {
    const YamlNode* outputs = model ? model->find(key) : nullptr;
    if (!outputs) continue;
    const bool objects = key[0] == 'o';
    const auto& names = objects ? m.object_names : m.action_names;
    if (!outputs->is_sequence() || outputs->items.empty()) {
      return c.fail(outputs->line, std::string("`") + key + "` must be a non-empty list of `TRUE OBSERVED` label pairs");
    }
    std::vector<dbn::LabelledOutput> pairs;
    for (const YamlNode& item : outputs->items) {
      std::istringstream in(item.scalar);
      std::string truth, seen, extra;
      in >> truth >> seen >> extra;
      const long t = find_name(names, truth), o = find_name(names, seen);
      if (!item.is_scalar() || seen.empty() || !extra.empty()) {
        return c.fail(item.line, std::string("`") + key + "` entries are `TRUE OBSERVED`, found `" + item.scalar + "`");
      }
      if (t < 0 || o < 0) {
        return c.fail(item.line, std::string("`") + key + "`: unknown " + (objects ? "object" : "action") + " `" +
                                     (t < 0 ? truth : seen) + "`");
      }
      pairs.push_back({static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(o)});
      (objects ? out.object_outputs : out.action_outputs).push_back(truth + " " + seen);
    }
    dbn::LabelChannel& channel = objects ? m.object_channel : m.action_channel;
    if (dbn::learn_label_channel(names.size(), pairs, out.learn.alpha, channel) != Status::kOk) {
      return c.fail(outputs->line, std::string("`") + key + "` cannot be learned");
    }
  }
  dbn::Storage storage = out.storage == StorageSetting::kDense    ? dbn::Storage::kDense
                         : out.storage == StorageSetting::kSparse ? dbn::Storage::kSparse
                                                                  : dbn::preferred_storage(m);
  if (dbn::convert_storage(m, storage) != Status::kOk) {
    return c.fail(model ? model->line : root.line, "dense storage exceeds kMaxDenseEntries; use `storage: sparse`");
  }
  const dbn::Precision p = out.precision == PrecisionSetting::kDouble   ? dbn::Precision::kDouble
                           : out.precision == PrecisionSetting::kSingle ? dbn::Precision::kSingle
                                                                        : dbn::preferred_precision(m);
  if (dbn::set_precision(m, p) != Status::kOk) {
    return c.fail(precision ? precision->line : root.line, "`precision: single` needs sparse storage");
  }
  return true;
}

bool load_model_config(const std::string& path, ModelConfig& out, std::string& error) {
  YamlNode root;
  if (!load_yaml_file(path, root, error)) return false;
  return model_from_yaml(root, path, out, error);
}

std::string model_to_yaml(const ModelConfig& cfg) {
  const dbn::TaskModel& m = cfg.model;
  std::ostringstream os;
  os.precision(17);
  auto list = [&](const char* key, const std::vector<std::string>& names, std::size_t from) {
    os << key << ": [";
    for (std::size_t k = from; k < names.size(); ++k) os << (k > from ? ", " : "") << names[k];
    os << "]\n";
  };
  os << "# taskrec task model, written by taskrec-dbn; the format is documented in config/kitchen.yaml.\n";
  list("objects", m.object_names, 1);
  list("actions", m.action_names, 1);
  // The background task `unknown` is learned from the settings, not listed.
  std::vector<std::string> known(m.task_names.begin(), m.task_names.begin() + static_cast<long>(m.unknown >= 0 ? static_cast<std::size_t>(m.unknown) : m.tasks()));
  list("tasks", known, 0);
  os << "model:\n  alpha: " << cfg.learn.alpha << "\n  storage: "
     << (cfg.storage == StorageSetting::kAuto ? "auto" : cfg.storage == StorageSetting::kDense ? "dense" : "sparse")
     << "\n  precision: "
     << (cfg.precision == PrecisionSetting::kAuto     ? "auto"
         : cfg.precision == PrecisionSetting::kDouble ? "double"
                                                      : "single")
     << "\n  object_confusion: " << cfg.learn.object_confusion << "\n  action_confusion: "
     << cfg.learn.action_confusion << "\n  task_switching: "
     << (cfg.learn.task_switching == dbn::TaskSwitching::kPooled  ? "pooled"
         : cfg.learn.task_switching == dbn::TaskSwitching::kFixed ? "fixed"
                                                                  : "per_subtask")
     << "\n";
  if (cfg.learn.task_switching == dbn::TaskSwitching::kFixed || cfg.learn.smoothing != dbn::Smoothing::kAddAlpha) {
    os << "  switch_rate: " << cfg.learn.switch_rate << "\n";
  }
  os << "  smoothing: " << dbn::to_string(cfg.learn.smoothing) << "\n  backoff_scale: " << cfg.learn.backoff_scale
     << "\n  global_share: " << cfg.learn.global_share << "\n  restart_rate: " << cfg.learn.restart_rate
     << "\n  unknown_prior: " << cfg.learn.unknown_prior << "\n";
  // Order 1 (no pair contexts) writes neither key, so such a file reads as it did before orders existed.
  if (cfg.learn.order == 2) os << "  order: 2\n  context_scale: " << cfg.learn.context_scale << "\n";
  for (const auto* outputs : {&cfg.object_outputs, &cfg.action_outputs}) {
    if (outputs->empty()) continue;
    os << (outputs == &cfg.object_outputs ? "  object_outputs: [" : "  action_outputs: [");
    for (std::size_t k = 0; k < outputs->size(); ++k) os << (k ? ", " : "") << (*outputs)[k];
    os << "]\n";
  }
  const auto& r = cfg.recognition;
  os << "recognition:\n  engine: " << dbn::to_string(r.engine) << "\n  recognized_threshold: "
     << r.recognized_threshold << "\n  report_threshold: " << r.report_threshold
     << "\n  correction_floor: " << r.correction_floor << "\n  evidence_floor: " << r.filter.evidence_floor
     << "\n  prediction_steps: " << cfg.prediction_steps << "\n  deviation_threshold: " << r.deviation_threshold
     << "\n";
  os << "sequences:\n";
  for (const NamedSequence& ns : cfg.sequences) {
    os << "  - name: \"" << ns.name << "\"\n    task: " << m.task_names[ns.sequence.task] << "\n    steps: [";
    bool first = true;
    for (std::uint32_t s : ns.sequence.subtasks) {
      if (s == m.nothing) continue;
      os << (first ? "" : ", ") << m.subtask_name(s);
      first = false;
    }
    os << "]\n";
  }
  return os.str();
}

}  // namespace taskrec::io

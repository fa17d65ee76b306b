#include "firmware_like/io/gesture_config.hpp"

#include <cmath>
#include <cstdio>

#include "algo/actions/features.hpp"
#include "firmware_like/io/yaml_fields.hpp"

namespace taskrec::io {
namespace {

// A flow list of exactly `n` numbers in (lo, hi] or [lo, hi].
bool number_list(YamlFields& f, const YamlNode& node, const std::string& field, std::size_t n, double lo, double hi,
                 bool open_low, double* out) {
  if (!node.is_sequence() || node.items.size() != n) {
    return f.fail(node.line, "`" + field + "` must be a list of " + std::to_string(n) + " numbers");
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::string name = field + "[" + std::to_string(k) + "]";
    if (!f.number(node.items[k], name, lo, hi, out[k])) return false;
    if (open_low && !(out[k] > lo)) return f.fail(node.items[k].line, "`" + name + "` must be > " + std::to_string(lo));
  }
  return true;
}

bool read_model(YamlFields& f, const YamlNode& node, std::size_t index, std::size_t dims, std::string& name,
                actions::GaussianHmm& h) {
  const std::string where = "models[" + std::to_string(index) + "]";
  if (!f.mapping(node, where, {"name", "states", "mixtures", "stay", "weight", "mean", "variance"})) return false;
  const YamlNode* n = node.find("name");
  if (n == nullptr || !f.text(*n, where + ".name", name) || name.empty()) {
    return f.fail(node.line, "`" + where + ".name` is required");
  }
  const std::string w = "models." + name;
  long long states = 0;
  const YamlNode* s = node.find("states");
  if (s == nullptr) return f.fail(node.line, "`" + w + ".states` is required");
  if (!f.integer(*s, w + ".states", 1, static_cast<long long>(capacity::kMaxHmmStates), states)) return false;
  h = actions::GaussianHmm{};
  h.states = static_cast<std::size_t>(states);
  h.dims = dims;
  h.initial[0] = 1;
  if (node.find("mixtures")) {
    long long mixtures = 1;
    if (!f.integer(*node.find("mixtures"), w + ".mixtures", 1, static_cast<long long>(capacity::kMaxMixtures), mixtures)) {
      return false;
    }
    h.mixtures = static_cast<std::size_t>(mixtures);
  }
  const std::size_t M = h.mixtures;
  const YamlNode* weight = node.find("weight");
  if (M > 1 && weight == nullptr) return f.fail(node.line, "`" + w + ".weight` is required with mixtures > 1");
  if (M == 1 && weight != nullptr) return f.fail(weight->line, "`" + w + ".weight` needs mixtures > 1");
  if (weight != nullptr) {
    if (!weight->is_sequence() || weight->items.size() != h.states) {
      return f.fail(weight->line, "`" + w + ".weight` must list " + std::to_string(h.states) + " states");
    }
    for (std::size_t i = 0; i < h.states; ++i) {
      const std::string field = w + ".weight[" + std::to_string(i) + "]";
      if (!number_list(f, weight->items[i], field, M, 0, 1, false, &h.weight[i * actions::GaussianHmm::M])) return false;
      double sum = 0;
      for (std::size_t m = 0; m < M; ++m) sum += h.w(i, m);
      if (std::fabs(sum - 1) > 1e-6) return f.fail(weight->items[i].line, "`" + field + "` must sum to 1");
    }
  }
  const YamlNode* stay = node.find("stay");
  if (stay == nullptr) return f.fail(node.line, "`" + w + ".stay` is required");
  double a[capacity::kMaxHmmStates] = {};
  if (!number_list(f, *stay, w + ".stay", h.states, 0, 1, true, a)) return false;
  if (a[h.states - 1] != 1) return f.fail(stay->line, "`" + w + ".stay` of the last state must be 1 (it ends there)");
  for (std::size_t i = 0; i < h.states; ++i) {
    h.a(i, i) = a[i];
    if (i + 1 < h.states) h.a(i, i + 1) = 1 - a[i];
  }
  for (const char* key : {"mean", "variance"}) {
    const bool var = key[0] == 'v';
    const YamlNode* rows = node.find(key);
    const std::string field = w + "." + key;
    if (rows == nullptr) return f.fail(node.line, "`" + field + "` is required");
    // One row per state, or with mixtures one per (state, component), state-major.
    if (!rows->is_sequence() || rows->items.size() != h.states * M) {
      return f.fail(rows->line, "`" + field + "` must list " +
                                    (M == 1 ? std::to_string(h.states) + " states"
                                            : std::to_string(h.states * M) + " rows (states x mixtures)"));
    }
    for (std::size_t r = 0; r < h.states * M; ++r) {
      double* out = var ? &h.var(r / M, 0, r % M) : &h.mu(r / M, 0, r % M);
      if (!number_list(f, rows->items[r], field + "[" + std::to_string(r) + "]", dims, var ? 0 : -1e6, 1e6, var, out)) {
        return false;
      }
    }
  }
  if (actions::validate(h) != Status::kOk) return f.fail(node.line, "`" + w + "` is not a valid model");
  return true;
}

}  // namespace

bool gesture_config_from_yaml(const YamlNode& root, const std::string& file, GestureConfig& out, std::string& error) {
  YamlFields f(file, error);
  out = GestureConfig{};
  out.path = file;
  if (!f.mapping(root, "the file", {"gestures"})) return false;
  const YamlNode* g = root.find("gestures");
  if (g == nullptr) return f.fail(root.line, "`gestures` is required");
  if (!f.mapping(*g, "gestures", {"features", "window", "smoothing", "threshold_bias", "temperature", "idle", "spotter", "models"})) {
    return false;
  }
  long long dims = 0;
  const YamlNode* d = g->find("features");
  if (d == nullptr) return f.fail(g->line, "`gestures.features` is required");
  if (!f.integer(*d, "gestures.features", static_cast<long long>(actions::kMotionFeatures),
                 static_cast<long long>(actions::kMotionFeatures), dims)) {
    return false;
  }
  actions::GesturePipelineOptions& o = out.options;
  if (!f.count(g, "window", 1, static_cast<long long>(capacity::kMaxWindowFrames), o.window)) return false;
  if (!f.count(g, "smoothing", 1, static_cast<long long>(capacity::kMaxSmoothingFrames), o.smoothing)) return false;
  if (!f.number(g, "threshold_bias", -50, 50, o.threshold_bias)) return false;
  if (!f.number(g, "temperature", 0, 1000, o.temperature)) return false;
  if (!f.text(g, "idle", out.idle)) return false;
  if (const YamlNode* sp = g->find("spotter")) {
    if (!f.mapping(*sp, "gestures.spotter", {"min_frames", "release_frames", "threshold_bias", "suppress_overlap",
                                                    "hold_frames", "entry_penalty"})) return false;
    if (!f.count(sp, "release_frames", 0, 30, o.spotter.release_frames)) return false;
    if (!f.count(sp, "min_frames", 1, 1000, o.spotter.min_frames)) return false;
    if (!f.number(sp, "threshold_bias", -50, 50, o.spotter.threshold_bias)) return false;
    if (sp->find("suppress_overlap") && !f.number(sp, "suppress_overlap", 0, 1, o.spotter.suppress_overlap)) return false;
    if (sp->find("hold_frames") && !f.count(sp, "hold_frames", 0, 120, o.spotter.hold_frames)) return false;
    if (sp->find("entry_penalty") && !f.number(sp, "entry_penalty", 0, 1000, o.spotter.entry_penalty)) return false;
  }
  const YamlNode* models = g->find("models");
  if (models == nullptr) return f.fail(g->line, "`gestures.models` is required");
  if (!models->is_sequence() || models->items.empty()) {
    return f.fail(models->line, "`gestures.models` must be a list of models");
  }
  if (models->items.size() > capacity::kMaxGestures) {
    return f.fail(models->line, "`gestures.models` lists " + std::to_string(models->items.size()) +
                                    " models, more than kMaxGestures = " + std::to_string(capacity::kMaxGestures));
  }
  std::size_t total_states = 0;
  for (std::size_t k = 0; k < models->items.size(); ++k) {
    std::string name;
    actions::GaussianHmm h;
    if (!read_model(f, models->items[k], k, static_cast<std::size_t>(dims), name, h)) return false;
    for (const auto& other : out.names) {
      if (other == name) return f.fail(models->items[k].line, "duplicate model `" + name + "`");
    }
    total_states += h.states;
    out.names.push_back(name);
    out.models.push_back(h);
  }
  if (total_states > capacity::kMaxThresholdStates) {
    return f.fail(models->line, "the models have " + std::to_string(total_states) +
                                    " states in all, more than kMaxThresholdStates = " +
                                    std::to_string(capacity::kMaxThresholdStates));
  }
  o.spotter.idle_gesture = -1;
  if (!out.idle.empty()) {
    for (std::size_t k = 0; k < out.names.size(); ++k) {
      if (out.names[k] == out.idle) o.spotter.idle_gesture = static_cast<int>(k);
    }
    if (o.spotter.idle_gesture < 0) {
      const YamlNode* idle = g->find("idle");
      return f.fail(idle->line, "`gestures.idle` names `" + out.idle + "`, which is not a model");
    }
  }
  return true;
}

bool load_gesture_config(const std::string& path, GestureConfig& out, std::string& error) {
  YamlNode root;
  if (!load_yaml_file(path, root, error)) return false;
  return gesture_config_from_yaml(root, path, out, error);
}

std::string gesture_config_to_yaml(const GestureConfig& c, const std::string& comment) {
  std::string s;
  std::size_t from = 0;
  while (from < comment.size()) {
    const std::size_t end = comment.find('\n', from);
    const std::string line = comment.substr(from, end == std::string::npos ? std::string::npos : end - from);
    s += line.empty() ? "#\n" : "# " + line + "\n";
    if (end == std::string::npos) break;
    from = end + 1;
  }
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return std::string(buf);
  };
  const actions::GesturePipelineOptions& o = c.options;
  s += "gestures:\n";
  s += "  features: " + std::to_string(c.models.empty() ? actions::kMotionFeatures : c.models[0].dims) +
       "            # values per frame (algo/actions/features.hpp)\n";
  s += "  window: " + std::to_string(o.window) + "              # frames of the sliding window, [1, 120]\n";
  s += "  smoothing: " + std::to_string(o.smoothing) + "           # frames of the joints' moving average, [1, 8]\n";
  s += "  threshold_bias: " + num(o.threshold_bias) + "   # nats per frame added to the threshold model\n";
  s += "  temperature: " + num(o.temperature) + "      # nats per frame of the n-best posteriors (0: exact)\n";
  s += "  idle: \"" + c.idle + "\"             # never spotted as an event\n";
  s += "  spotter:\n";
  s += "    min_frames: " + std::to_string(o.spotter.min_frames) + "          # shorter executions are not reported\n";
  s += "    release_frames: " + std::to_string(o.spotter.release_frames) + "      # frames another path may lead before an execution ends\n";
  s += "    threshold_bias: " + num(o.spotter.threshold_bias) + "   # nats per frame added to the filler model\n";
  s += "    suppress_overlap: " + num(o.spotter.suppress_overlap) + "  # executions overlapping by more of the shorter are one\n";
  s += "    hold_frames: " + std::to_string(o.spotter.hold_frames) + "         # frames an execution waits for an overlapping one\n";
  s += "    entry_penalty: " + num(o.spotter.entry_penalty) + "     # nats charged for entering a gesture (insertion penalty)\n";
  s += "  models:\n";
  for (std::size_t k = 0; k < c.models.size(); ++k) {
    const actions::GaussianHmm& h = c.models[k];
    s += "    - name: " + c.names[k] + "\n";
    s += "      states: " + std::to_string(h.states) + "\n";
    if (h.mixtures > 1) s += "      mixtures: " + std::to_string(h.mixtures) + "\n";
    s += "      stay: [";
    for (std::size_t i = 0; i < h.states; ++i) s += (i ? ", " : "") + num(i + 1 < h.states ? h.a(i, i) : 1.0);
    s += "]\n";
    if (h.mixtures > 1) {
      s += "      weight:\n";
      for (std::size_t i = 0; i < h.states; ++i) {
        s += "        - [";
        for (std::size_t m = 0; m < h.mixtures; ++m) s += (m ? ", " : "") + num(h.w(i, m));
        s += "]\n";
      }
    }
    for (const char* key : {"mean", "variance"}) {
      s += std::string("      ") + key + ":\n";
      for (std::size_t r = 0; r < h.states * h.mixtures; ++r) {
        const std::size_t i = r / h.mixtures, m = r % h.mixtures;
        s += "        - [";
        for (std::size_t d = 0; d < h.dims; ++d) s += (d ? ", " : "") + num(key[0] == 'm' ? h.mu(i, d, m) : h.var(i, d, m));
        s += "]\n";
      }
    }
  }
  return s;
}

}  // namespace taskrec::io

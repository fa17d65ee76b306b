#include "firmware_like/app/scenario_config.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "firmware_like/io/yaml_fields.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "hal/fake/kitchen.hpp"

namespace taskrec::io {

static_assert(hal::sim::KitchenLayout{}.table_y0 == kSimTableNearEdgeY,
              "the configuration's check of the table camera's place and the simulated table disagree");

hal::sim::KitchenLayout sim_layout(const RuntimeConfig& config) {
  hal::sim::KitchenLayout layout;
  const hal::CameraPose pose = config.table_camera();
  layout.camera = pose.position;
  layout.camera_yaw_rad = pose.yaw_rad;
  layout.camera_pitch_rad = pose.pitch_rad;
  return layout;
}

namespace {

int object_index(const std::string& name) {
  for (std::size_t k = 0; k < hal::sim::kKitchenObjects; ++k) {
    if (name == hal::sim::kObjects[k].name) return static_cast<int>(k);
  }
  return -1;
}

std::string object_list() {
  std::string s;
  for (const auto& o : hal::sim::kObjects) s.append(s.empty() ? "" : ", ").append(o.name);
  return s;
}

// "take cup", "take cup 50", "rest", "rest 15".
bool parse_step(YamlFields& f, const YamlNode& item, hal::sim::ScriptStep& step) {
  if (!item.is_scalar()) return f.fail(item.line, "a script step is `gesture [object] [frames]`");
  std::istringstream in(item.scalar);
  std::string gesture, word, extra;
  in >> gesture;
  const int g = hal::gesture_from_name(gesture.c_str());
  if (g < 0) {
    return f.fail(item.line, std::string("unknown gesture `").append(gesture).append(
                                 "` (rest, take, release, cut, pour, point, stop, start)"));
  }
  step.gesture = static_cast<hal::Gesture>(g);
  step.frames = hal::sim::default_gesture_frames(step.gesture);
  const bool needs_object = step.gesture == hal::Gesture::kTake || step.gesture == hal::Gesture::kRelease ||
                            step.gesture == hal::Gesture::kCut || step.gesture == hal::Gesture::kPour;
  if (needs_object) {
    if (!(in >> word)) return f.fail(item.line, std::string("`").append(gesture).append("` needs an object"));
    step.object = object_index(word);
    if (step.object < 0) {
      return f.fail(item.line, std::string("unknown object `").append(word).append("` (").append(object_list()).append(")"));
    }
  }
  if (in >> word) {
    char* end = nullptr;
    const long n = std::strtol(word.c_str(), &end, 10);
    if (*end != '\0' || n < 5 || n > 3000) {
      return f.fail(item.line, std::string("`").append(word).append("`: a duration is a number of frames in [5, 3000]"));
    }
    step.frames = static_cast<std::uint32_t>(n);
  }
  if (in >> extra) return f.fail(item.line, std::string("unexpected `").append(extra).append("` in a script step"));
  return true;
}

bool parse_fault(YamlFields& f, const YamlNode& item, hal::sim::InjectedFault& fault) {
  if (!f.mapping(item, "faults", {"frame", "kind", "frames"})) return false;
  const YamlNode* kind = item.find("kind");
  if (!kind || !item.find("frame")) return f.fail(item.line, "a fault needs `frame` and `kind`");
  bool known = false;
  for (std::size_t k = 0; k < sizeof hal::sim::kFaultKindNames / sizeof hal::sim::kFaultKindNames[0]; ++k) {
    if (kind->scalar == hal::sim::kFaultKindNames[k]) {
      fault.kind = static_cast<hal::sim::FaultKind>(k);
      known = true;
    }
  }
  if (!known) {
    return f.fail(kind->line, std::string("unknown fault kind `").append(kind->scalar).append(
                                  "` (drop, freeze_timestamp, zero_depth, out_of_range, nan_skeleton, vanish)"));
  }
  return f.count(&item, "frame", 0, 1000000, fault.frame) && f.count(&item, "frames", 1, 100000, fault.frames);
}

}  // namespace

bool scenario_from_text(const std::string& text, const std::string& file, hal::sim::Scenario& out,
                        std::string& error) {
  YamlNode root;
  if (!parse_yaml(text, file, root, error)) return false;
  YamlFields f(file, error);
  out = hal::sim::Scenario{};
  if (!f.mapping(root, "scenario", {"name", "task", "seed", "script", "noise", "faults", "hard_to_see",
                                    "hard_to_see_dropout"})) {
    return false;
  }
  if (const YamlNode* hard = root.find("hard_to_see")) {
    if (!hard->is_sequence()) return f.fail(hard->line, "`hard_to_see` must be a list of objects");
    for (const YamlNode& item : hard->items) {
      const int object = object_index(item.scalar);
      if (object < 0) {
        return f.fail(item.line, std::string("hard_to_see: unknown object `").append(hal::excerpt(item.scalar)).append("` (").append(
                                     object_list()).append(")"));
      }
      out.hard_to_see[static_cast<std::size_t>(object)] = true;
    }
  }
  if (!f.number(&root, "hard_to_see_dropout", 0, 1, out.hard_to_see_dropout)) return false;
  if (!f.text(&root, "name", out.name) || !f.text(&root, "task", out.expected_task) ||
      !f.count(&root, "seed", 0, 0x7fffffffffffffffLL, out.seed)) {
    return false;
  }
  const YamlNode* script = root.find("script");
  if (!script) return f.fail(root.line, "missing field `script` (a list of gestures)");
  if (!script->is_sequence() || script->items.empty()) return f.fail(script->line, "`script` must be a non-empty list");
  if (script->items.size() > capacity::kMaxScriptGestures) {
    return f.fail(script->line, std::string("`script` has ").append(std::to_string(script->items.size())).append(
                                    " steps, more than kMaxScriptGestures"));
  }
  for (const YamlNode& item : script->items) {
    if (!parse_step(f, item, out.script[out.steps])) return false;
    ++out.steps;
  }
  // Each take must be of a free hand and each release of the object held: a script that cannot happen is
  // refused here rather than rendered wrongly.
  int held = -1;
  for (std::size_t k = 0; k < out.steps; ++k) {
    const auto& s = out.script[k];
    const int line = script->items[k].line;
    if (s.gesture == hal::Gesture::kTake) {
      if (held >= 0) return f.fail(line, std::string("take while holding ").append(hal::sim::kObjects[held].name));
      held = s.object;
    } else if (s.gesture == hal::Gesture::kRelease || s.gesture == hal::Gesture::kPour ||
               s.gesture == hal::Gesture::kCut) {
      if (held != s.object) {
        return f.fail(line, std::string(hal::kGestureNames[static_cast<int>(s.gesture)]).append(" ").append(
                                hal::sim::kObjects[s.object].name).append(" without holding it"));
      }
      if (s.gesture == hal::Gesture::kRelease) held = -1;
    }
  }
  if (const YamlNode* noise = root.find("noise")) {
    if (!f.mapping(*noise, "noise", {"sigma_a_m", "sigma_b_per_m", "edge_dropout", "edge_threshold"}) ||
        !f.number(noise, "sigma_a_m", 0, 0.1, out.noise_a_m) ||
        !f.number(noise, "sigma_b_per_m", 0, 0.1, out.noise_b_per_m) ||
        !f.number(noise, "edge_dropout", 0, 1, out.edge_dropout) ||
        !f.number(noise, "edge_threshold", 0.001, 1, out.edge_threshold)) {
      return false;
    }
  }
  if (const YamlNode* faults = root.find("faults")) {
    if (!faults->is_sequence()) return f.fail(faults->line, "`faults` must be a list");
    if (faults->items.size() > capacity::kMaxInjectedFaults) {
      return f.fail(faults->line, "more faults than kMaxInjectedFaults");
    }
    for (const YamlNode& item : faults->items) {
      if (!parse_fault(f, item, out.fault[out.faults])) return false;
      ++out.faults;
    }
  }
  return true;
}

bool load_scenario(const std::string& path, hal::sim::Scenario& out, std::string& error) {
  std::string text;
  if (hal::read_whole_file(path, hal::kMaxTextFileBytes, text, error) != hal::HalStatus::kOk) return false;
  return scenario_from_text(text, path, out, error);
}

bool check_scenario_task(const hal::sim::Scenario& scenario, const std::vector<std::string>& task_names,
                         const std::string& scenario_file, const std::string& model_file, std::string& error) {
  if (scenario.expected_task.empty()) return true;
  std::string list;
  for (const std::string& t : task_names) {
    if (t == scenario.expected_task) return true;
    list.append(list.empty() ? "" : ", ").append(t);
  }
  error = std::string(scenario_file).append(": task `").append(hal::excerpt(scenario.expected_task))
              .append("` is not a task of the model ").append(model_file).append(" (").append(list).append(")");
  return false;
}

}  // namespace taskrec::io

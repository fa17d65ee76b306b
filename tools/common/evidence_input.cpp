#include "tools/common/evidence_input.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hal/common/excerpt.hpp"
#include "firmware_like/io/model_config.hpp"
#include "tools/common/json_reader.hpp"

namespace taskrec::tools {

namespace {

// Fills v (size n) from a JSON label or {label: p} map against `names`; throws JsonError.
void fill(const JsonValue& j, const std::vector<std::string>& names, const char* what, double* v, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) v[k] = 0.0;
  if (j.is_string()) {
    if (j.string == "unknown") {
      for (std::size_t k = 0; k < n; ++k) v[k] = 1.0 / static_cast<double>(n);
      return;
    }
    const long l = io::find_name(names, j.string);
    if (l < 0) throw JsonError(std::string("unknown ") + what + " `" + hal::excerpt(j.string) + "`");
    v[l] = 1.0;
    return;
  }
  if (!j.is_object()) throw JsonError(std::string("`") + what + "` must be a label or an object of probabilities");
  double largest = 0.0;
  for (const auto& [label, p] : j.object) {
    const long l = io::find_name(names, label);
    if (l < 0) throw JsonError(std::string("unknown ") + what + " `" + hal::excerpt(label) + "`");
    if (!p.is_number() || !std::isfinite(p.number) || p.number < 0.0) {
      throw JsonError(std::string("`") + what + "." + hal::excerpt(label) + "` must be a non-negative number");
    }
    v[l] = p.number;
    largest = std::max(largest, p.number);
  }
  if (!(largest > 0.0)) throw JsonError(std::string("`") + what + "` has no positive probability");
  // Only the ratios matter (the filter normalises the evidence's product): dividing by the largest keeps
  // them and makes every value at most 1, so values near the largest double cannot sum to infinity.
  for (std::size_t k = 0; k < n; ++k) v[k] /= largest;
}

}  // namespace

LineKind parse_evidence_line(const dbn::TaskModel& m, const std::string& raw, dbn::Evidence& e, std::string& error) {
  std::size_t b = raw.find_first_not_of(" \t\r");
  if (b == std::string::npos || raw[b] == '#') return LineKind::kBlank;
  const std::string line = raw.substr(b, raw.find_last_not_of(" \t\r") - b + 1);
  e.reset(m.objects(), m.actions());
  if (line[0] == '{') {
    try {
      const JsonValue j = parse_json(line);
      if (!j.is_object()) throw JsonError("expected a JSON object");
      for (const auto& [k, v] : j.object) {
        if (k != "action" && k != "object") throw JsonError("unknown field `" + hal::excerpt(k) + "`");
      }
      fill(j.at("action"), m.action_names, "action", e.action.data(), m.actions());
      fill(j.at("object"), m.object_names, "object", e.object.data(), m.objects());
    } catch (const JsonError& ex) {
      error = ex.what();
      return LineKind::kError;
    }
    return LineKind::kEvidence;
  }
  std::istringstream in(line);
  std::string a, o, extra;
  in >> a >> o >> extra;
  if (a == "nothing" && o.empty()) {
    e.set_action(0);
    e.set_object(0);
    return LineKind::kEvidence;
  }
  if (o.empty() || !extra.empty()) {
    error = "expected `ACTION OBJECT` or a JSON object, found `" + hal::excerpt(line) + "`";
    return LineKind::kError;
  }
  const long action = a == "unknown" ? -1 : io::find_name(m.action_names, a);
  const long object = o == "unknown" ? -1 : io::find_name(m.object_names, o);
  if (a != "unknown" && action < 0) {
    error = "unknown action `" + hal::excerpt(a) + "`";
    return LineKind::kError;
  }
  if (o != "unknown" && object < 0) {
    error = "unknown object `" + hal::excerpt(o) + "`";
    return LineKind::kError;
  }
  e.set_action(action);
  e.set_object(object);
  return LineKind::kEvidence;
}

}  // namespace taskrec::tools

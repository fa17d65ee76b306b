#include "tools/score/score_events.hpp"

#include <algorithm>
#include <stdexcept>

#include "firmware_like/io/model_config.hpp"
#include "tools/common/json_reader.hpp"

namespace taskrec::tools {

namespace {

long label(const std::vector<std::string>& names, const JsonValue* v) {
  return v && v->is_string() ? io::find_name(names, v->string) : -1;
}

std::uint64_t frame_of(const JsonValue& e, const char* key, const std::string& where) {
  const JsonValue* v = e.find(key);
  if (!v || !v->is_number() || v->number < 0) throw std::runtime_error(where + ": observation without `" + key + "`");
  return static_cast<std::uint64_t>(v->number);
}

}  // namespace

EventScores score_events(const std::vector<std::string>& lines, const std::string& file, const dbn::TaskModel& model,
                         hal::GroundTruthSource& truth) {
  score::ObservationScorer scorer;
  scorer.init(model, truth);
  EventScores out;
  std::uint64_t next_frame = 0;  // the truth of frames below it is recorded
  const auto record_through = [&](std::uint64_t last) {
    for (; next_frame <= last; ++next_frame) {
      hal::GroundTruth t;
      if (truth.truth(next_frame, t) == hal::HalStatus::kOk) {
        scorer.record(next_frame, t);
        ++out.frames;
      }
    }
  };
  std::uint64_t last_frame = 0;
  bool pending = false;  // the last observation waits for its step or skip
  for (std::size_t n = 0; n < lines.size(); ++n) {
    if (lines[n].empty()) continue;
    const std::string where = file + ":" + std::to_string(n + 1);
    JsonValue e;
    try {
      e = parse_json(lines[n]);
    } catch (const std::exception& ex) {
      throw std::runtime_error(where + ": " + ex.what());
    }
    if (!e.is_object() || !e.find("type") || !e.at("type").is_string()) {
      throw std::runtime_error(where + ": not an event (a JSON object with a `type`)");
    }
    const std::string& type = e.at("type").string;
    if (const JsonValue* f = e.find("frame"); f && f->is_number() && f->number >= 0) {
      last_frame = std::max(last_frame, static_cast<std::uint64_t>(f->number));
    }
    if (type == "stats") {
      if (const JsonValue* f = e.find("frames"); f && f->is_number() && f->number >= 1) {
        last_frame = std::max(last_frame, static_cast<std::uint64_t>(f->number) - 1);
      }
      continue;
    }
    if ((type == "step" || type == "skip") && pending) {
      pending = false;
      ScoredObservation& o = out.observations.back();
      if (type == "step") {
        o.accepted = true;
        const JsonValue* c = e.find("corrected");
        const JsonValue* a = c ? c->find("action") : nullptr;
        const JsonValue* b = c ? c->find("object") : nullptr;
        const JsonValue* al = a ? a->find("label") : nullptr;
        const JsonValue* bl = b ? b->find("label") : nullptr;
        o.corrected_action = al && al->is_string() ? al->string : "";
        o.corrected_object = bl && bl->is_string() ? bl->string : "";
        if (o.verdict.scored) scorer.corrected(o.verdict, label(model.action_names, al), label(model.object_names, bl));
      }
      continue;
    }
    if (type != "observation") continue;
    pending = false;
    const JsonValue* perception = e.find("perception");
    if (!perception || !perception->is_string() || perception->string != "real") continue;
    ScoredObservation o;
    o.frame = frame_of(e, "frame", where);
    o.start_frame = frame_of(e, "start_frame", where);
    o.end_frame = frame_of(e, "end_frame", where);
    const JsonValue* source = e.find("source");
    const JsonValue* action = e.find("action");
    const JsonValue* object = e.find("object");
    o.source = source && source->is_string() ? source->string : "";
    o.action = action && action->is_string() ? action->string : "";
    o.object = object && object->is_string() ? object->string : "";
    record_through(o.frame);
    o.verdict = scorer.score(o.start_frame, o.end_frame, label(model.action_names, action),
                             label(model.object_names, object));
    out.observations.push_back(o);
    pending = true;
  }
  record_through(last_frame);
  out.scores = scorer.scores();
  return out;
}

}  // namespace taskrec::tools

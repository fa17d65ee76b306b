#include "firmware_like/events/loop_events.hpp"

#include <cmath>

namespace taskrec::events {

namespace {

void name_or_null(JsonWriter& w, MaybeName name) {
  if (name) w.string(name);
  else w.null();
}

void cycle_and_frame(JsonWriter& w, std::uint64_t cycle, std::uint64_t frame) {
  w.key("cycle");
  w.integer(static_cast<long long>(cycle));
  w.key("frame");
  w.integer(static_cast<long long>(frame));
}

}  // namespace

double rounded(double v) { return std::round(v * 10000.0) / 10000.0; }

void begin_event(JsonWriter& w, const char* type, long long seq) {
  w.clear();
  w.begin_object();
  w.key("type");
  w.string(type);
  w.key("seq");
  w.integer(seq);
}

void write_metres(JsonWriter& w, Vec3 p) {
  w.begin_array();
  for (float v : {p.x, p.y, p.z}) w.number(std::round(v * 1000.0) / 1000.0);
  w.end_array();
}

void write_event(JsonWriter& w, long long seq, const FaultEvent& e) {
  begin_event(w, "fault", seq);
  w.key("cycle");
  w.integer(static_cast<long long>(e.cycle));
  w.key("t_us");
  w.integer(e.t_us);
  w.key("fault");
  w.string(e.fault);
  w.key("status");
  w.string(e.status);
  w.key("message");
  w.string(e.message);
  w.end_object();
}

void write_event(JsonWriter& w, long long seq, const FrameEvent& e) {
  begin_event(w, "frame", seq);
  cycle_and_frame(w, e.cycle, e.frame);
  w.key("t_us");
  w.integer(e.t_us);
  w.key("device_ts");
  w.integer(e.device_ts);
  w.key("valid_depth");
  w.integer(e.valid_depth);
  w.key("mean_depth_mm");
  w.integer(e.mean_depth_mm);
  w.key("depth_digest");
  w.integer(e.depth_digest);
  w.key("rgb");
  w.boolean(e.rgb);
  w.key("skeleton");
  if (e.skeleton) {
    w.begin_object();
    for (std::size_t j = 0; j < kJoints; ++j) {
      w.key(kJointNames[j]);
      write_metres(w, e.skeleton->joints[j].position());
    }
    w.end_object();
  } else {
    w.null();
  }
  if (e.has_truth) {
    w.key("truth");
    w.begin_object();
    w.key("gesture");
    w.string(e.truth_gesture);
    w.key("in_hand");
    name_or_null(w, e.truth_in_hand);
    w.end_object();
  }
  w.end_object();
}

void write_event(JsonWriter& w, long long seq, const ActionEvent& e) {
  begin_event(w, "action", seq);
  cycle_and_frame(w, e.cycle, e.frame);
  w.key("gesture");
  w.string(e.gesture);
  w.key("start_frame");
  w.integer(static_cast<long long>(e.start_frame));
  w.key("end_frame");
  w.integer(static_cast<long long>(e.end_frame));
  w.key("confidence");
  w.number(rounded(e.confidence));
  w.key("nbest");
  w.begin_array();
  for (std::size_t k = 0; k < e.best && k < ActionEvent::kMaxBest; ++k) {
    w.begin_object();
    w.key("gesture");
    w.string(e.best_gesture[k]);
    w.key("p");
    w.number(rounded(e.best_p[k]));
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

void write_event(JsonWriter& w, long long seq, const ObjectsEvent& e) {
  begin_event(w, "objects", seq);
  cycle_and_frame(w, e.cycle, e.frame);
  w.key("plane");
  if (e.plane_found) {
    w.begin_array();
    for (float v : e.plane) w.number(rounded(v));
    w.end_array();
  } else {
    w.null();
  }
  w.key("clusters");
  w.integer(static_cast<long long>(e.clusters));
  w.key("objects");
  w.begin_array();
  for (std::size_t n = 0; n < e.count; ++n) {
    const ObjectsEventObject& o = e.objects[n];
    w.begin_object();
    w.key("label");
    name_or_null(w, o.label);
    w.key("p");
    w.number(rounded(o.p));
    w.key("points");
    w.integer(o.points);
    w.key("centre");
    write_metres(w, o.centre);
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

void write_event(JsonWriter& w, long long seq, const TrackedEvent& e) {
  begin_event(w, "tracked", seq);
  cycle_and_frame(w, e.cycle, e.frame);
  w.key("label");
  name_or_null(w, e.label);
  w.key("p");
  w.number(rounded(e.p));
  w.key("position");
  write_metres(w, e.position);
  w.key("score");
  w.number(rounded(e.score));
  w.key("lost");
  w.boolean(e.lost);
  if (e.truth) {
    w.key("truth");
    w.string(e.truth);
  }
  w.end_object();
}

void write_event(JsonWriter& w, long long seq, const ObservationEvent& e) {
  begin_event(w, "observation", seq);
  cycle_and_frame(w, e.cycle, e.frame);
  w.key("perception");
  w.string(e.perception);
  w.key("source");
  w.string(e.source);
  w.key("action");
  w.string(e.action);
  w.key("object");
  name_or_null(w, e.object);
  if (e.has_frames) {
    w.key("start_frame");
    w.integer(static_cast<long long>(e.start_frame));
    w.key("end_frame");
    w.integer(static_cast<long long>(e.end_frame));
  }
  w.end_object();
}

const EventSchema kEventSchema[] = {
    {"step", "type seq t observed task recognized subtask next corrected inconsistent evidence_p log_likelihood "
             "surprise deviation unknown"},
    {"skip", "type seq t observed"},
    {"fault", "type seq cycle t_us fault status message"},
    {"frame", "type seq cycle frame t_us device_ts valid_depth mean_depth_mm depth_digest rgb skeleton ?truth"},
    {"action", "type seq cycle frame gesture start_frame end_frame confidence nbest"},
    {"objects", "type seq cycle frame plane clusters objects"},
    {"tracked", "type seq cycle frame label p position score lost ?truth"},
    {"observation", "type seq cycle frame perception source action object ?start_frame ?end_frame"},
    {"stats", "type seq hal perception cycles frames faults fault_counts overruns allocations_after_start cycle_us "
              "load stages ?task events events_dropped wall_s"},
};
const std::size_t kEventSchemaCount = sizeof kEventSchema / sizeof kEventSchema[0];

}  // namespace taskrec::events

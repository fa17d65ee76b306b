#pragma once
// The runtime's events as a schema: one struct and one writer per event type (the `step` and `skip` events
// are step_event.hpp's). Every writer writes {"type", "seq", then the fields in the order kEventSchema
// lists them}; README's event table and tests/loop/test_event_schema.cpp check every event of a run against
// kEventSchema, so the written and the documented schema cannot drift apart. No allocation.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "algo/geometry/skeleton.hpp"
#include "algo/geometry/vec3.hpp"
#include "firmware_like/events/json_writer.hpp"

namespace taskrec::events {

// A name that may be absent: null in the event when `name` is null.
using MaybeName = const char*;

struct FaultEvent {
  std::uint64_t cycle = 0;
  std::int64_t t_us = 0;
  const char* fault = "";
  const char* status = "";
  const char* message = "";
};

struct FrameEvent {
  std::uint64_t cycle = 0, frame = 0;
  std::int64_t t_us = 0;
  std::uint32_t device_ts = 0;
  std::uint32_t valid_depth = 0;
  long long mean_depth_mm = 0;
  std::uint32_t depth_digest = 0;
  bool rgb = false;
  const Skeleton* skeleton = nullptr;  // null: `"skeleton":null`
  bool has_truth = false;              // `truth` only with a ground-truth source
  const char* truth_gesture = "";
  MaybeName truth_in_hand = nullptr;
};

struct ActionEvent {
  static constexpr std::size_t kMaxBest = 4;
  std::uint64_t cycle = 0, frame = 0;
  const char* gesture = "";
  std::uint64_t start_frame = 0, end_frame = 0;
  double confidence = 0;
  std::size_t best = 0;
  const char* best_gesture[kMaxBest] = {};
  double best_p[kMaxBest] = {};
};

struct ObjectsEventObject {
  MaybeName label = nullptr;
  float p = 0;
  std::uint32_t points = 0;
  Vec3 centre;
};
struct ObjectsEvent {
  std::uint64_t cycle = 0, frame = 0;
  bool plane_found = false;
  float plane[4] = {0, 0, 0, 0};
  std::size_t clusters = 0;
  const ObjectsEventObject* objects = nullptr;  // `count` of them
  std::size_t count = 0;
};

struct TrackedEvent {
  std::uint64_t cycle = 0, frame = 0;
  MaybeName label = nullptr;
  float p = 0;
  Vec3 position;
  float score = 0;
  bool lost = false;
  MaybeName truth = nullptr;  // absent when null
};

struct ObservationEvent {
  std::uint64_t cycle = 0, frame = 0;
  const char* perception = "real";  // "real" or "oracle"
  const char* source = "gesture";   // "gesture", "inferred", "truth"
  const char* action = "";
  MaybeName object = nullptr;
  bool has_frames = false;          // real perception: the frames observed
  std::uint64_t start_frame = 0, end_frame = 0;
};

// Each writer clears `w` and writes one whole event.
void write_event(JsonWriter& w, long long seq, const FaultEvent& e);
void write_event(JsonWriter& w, long long seq, const FrameEvent& e);
void write_event(JsonWriter& w, long long seq, const ActionEvent& e);
void write_event(JsonWriter& w, long long seq, const ObjectsEvent& e);
void write_event(JsonWriter& w, long long seq, const TrackedEvent& e);
void write_event(JsonWriter& w, long long seq, const ObservationEvent& e);

// Opens an event: clears `w`, opens the object, writes "type" and "seq".
void begin_event(JsonWriter& w, const char* type, long long seq);
// [x,y,z] rounded to 1 mm.
void write_metres(JsonWriter& w, Vec3 p);
// A probability or score as events write it: rounded to 1e-4.
double rounded(double v);

// The schema: per event type, its top-level fields in the order written; a field marked `?` may be absent.
// `step`, `skip` and `stats` included.
struct EventSchema {
  const char* type;
  const char* fields;  // space-separated
};
extern const EventSchema kEventSchema[];
extern const std::size_t kEventSchemaCount;

}  // namespace taskrec::events

#include "firmware_like/loop/runtime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "firmware_like/events/step_event.hpp"

namespace taskrec::loop {

namespace {

struct KnownStage {
  const char* name;
  void (Runtime::*fn)();
};

}  // namespace

Runtime::Runtime() = default;
Runtime::~Runtime() = default;

bool Runtime::init(const io::RuntimeConfig& config, const io::ModelConfig* model, const HalSet& hal,
                   const RuntimeOptions& options, std::string& error) {
  config_ = config;
  hal_ = hal;
  options_ = options;
  if (!hal_.clock || !hal_.perf || !hal_.sink) {
    error = "loop: the HAL needs a clock, a performance counter and an event sink";
    return false;
  }
  model_ = model ? &model->model : nullptr;
  // Perception only where its stages are in the table: a table without them needs no model files.
  const bool wants_perception = config.stage("gestures") || config.stage("objects") || config.stage("recognize") ||
                                config.stage("track") || config.stage("task");
  if (wants_perception && !init_perception(model, error)) return false;
  const bool real = gestures_ && hal_.skeleton && model;
  // The stage table: the configuration's rows, in its order, bound to the stages the loop has.
  static constexpr std::size_t kKnown = 12;
  const std::array<std::pair<const char*, StageFn>, kKnown> known = {{
      {"grab", &Runtime::stage_grab},
      {"grab_person", &Runtime::stage_grab_person},
      {"check", &Runtime::stage_check},
      {"skeleton", &Runtime::stage_skeleton},
      {"gestures", &Runtime::stage_gestures},
      {"objects", &Runtime::stage_objects},
      {"recognize", &Runtime::stage_recognize},
      {"track", &Runtime::stage_track},
      {"task", &Runtime::stage_task},
      {"oracle_perception", &Runtime::stage_oracle},
      {"record", &Runtime::stage_record},
      {"frame_event", &Runtime::stage_frame_event},
  }};
  if (config.stages.size() > capacity::kMaxStages) {
    error = std::string(config.path).append(": more stages than kMaxStages");
    return false;
  }
  stage_count_ = 0;
  for (const auto& s : config.stages) {
    StageFn fn = nullptr;
    for (const auto& k : known) {
      if (s.name == k.first) fn = k.second;
    }
    if (!fn) {
      std::string list;
      for (const auto& k : known) list.append(list.empty() ? "" : ", ").append(k.first);
      error = std::string(config.path).append(":").append(std::to_string(s.line)).append(": unknown stage `").append(
          s.name).append("` (the loop has: ").append(list).append(")");
      return false;
    }
    Stage& st = stages_[stage_count_++];
    st.fn = fn;
    st.report.name = nullptr;
    for (const auto& k : known) {
      if (s.name == k.first) st.report.name = k.first;
    }
    st.report.divider = s.divider;
    st.report.timing.allocate(s.budget_us);
    bool enabled = true;
    if (fn == &Runtime::stage_grab) enabled = hal_.camera != nullptr;
    if (fn == &Runtime::stage_grab_person) enabled = hal_.person_camera != nullptr;
    if (fn == &Runtime::stage_skeleton) enabled = hal_.skeleton != nullptr;
    // Real perception, when the loop has it, feeds the DBN; the oracle only stands in without it.
    if (fn == &Runtime::stage_oracle) enabled = hal_.truth != nullptr && model != nullptr && !real;
    if (fn == &Runtime::stage_gestures) enabled = gestures_ && hal_.skeleton;
    if (fn == &Runtime::stage_objects || fn == &Runtime::stage_recognize) enabled = object_recognizer_ && hal_.camera;
    if (fn == &Runtime::stage_track) enabled = tracker_ && hal_.camera && hal_.skeleton;
    if (fn == &Runtime::stage_task) enabled = real;
    if (fn == &Runtime::stage_record) enabled = hal_.recorder != nullptr;
    if (fn == &Runtime::stage_frame_event) enabled = config.frame_event_every > 0;
    st.report.enabled = enabled;
  }
  bool grabs = false;
  for (std::size_t k = 0; k < stage_count_; ++k) grabs = grabs || (stages_[k].fn == &Runtime::stage_grab && stages_[k].report.enabled);
  if (!grabs && options.max_cycles == 0) {
    error = std::string(config.path).append(": the stage table has no `grab` stage with a camera, so no stream can "
                                            "end the loop: give a number of cycles (--frames N)");
    return false;
  }
  cycle_timing_.allocate(static_cast<std::uint32_t>(config.frame_period_us));
  buffers_.allocate();
  frame_ = buffers_.view();
  person_transform_ = hal_.person_camera != nullptr && config.person_camera.present;
  if (person_transform_) {
    person_buffers_.allocate();
    person_frame_ = person_buffers_.view();
    // Both poses in the kitchen frame: p_world = A_p^T p_person + c_p, p_table = A_t (p_world - c_t).
    hal::sim::Vec3 tx, ty, tz, px, py, pz;
    hal::sim::camera_axes(config.sim.camera_yaw_rad, config.sim.camera_pitch_rad, tx, ty, tz);
    hal::sim::camera_axes(config.person_camera.yaw_rad, config.person_camera.pitch_rad, px, py, pz);
    const hal::sim::Vec3 ta[3] = {tx, ty, tz}, pa[3] = {px, py, pz};
    const hal::sim::Vec3 d = config.person_camera.position - config.sim.camera;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const hal::sim::Vec3 pj = pa[j];
        person_r_[3 * i + j] = hal::sim::dot(ta[i], pj);
      }
      person_t_[i] = hal::sim::dot(ta[i], d);
    }
  }
  line_.assign(capacity::kMaxEventBytes, 0);
  w_ = std::make_unique<events::JsonWriter>(line_.data(), line_.size());

  if (model && (hal_.truth || real)) {
    recognizer_ = std::make_unique<dbn::TaskRecognizer>(model->model, model->recognition);
    dbn_.active = true;
    // Scene objects and gestures -> the model's labels; a name the model lacks maps to -1 (its evidence is
    // then `unknown`, reported as such).
    object_map_.assign(hal_.truth ? hal_.truth->object_count() : 0, -1);
    for (std::size_t k = 0; k < object_map_.size(); ++k) {
      object_map_[k] = io::find_name(model->model.object_names, hal_.truth->object_name(k));
    }
    for (std::size_t g = 0; g < hal::kGestures; ++g) {
      action_map_[g] = io::find_name(model->model.action_names, hal::kGestureNames[g]);
    }
  }
  faults_.fill(0);
  seq_ = 0;
  cycle_ = frames_ = 0;
  ended_ = false;
  return true;
}

void Runtime::start() {
  started_ = true;
  allocations_in_cycles_ = 0;
  allocations_at_start_ = options_.allocation_count ? static_cast<long long>(options_.allocation_count()) : -1;
}

long long Runtime::allocations_after_start() const {
  if (allocations_at_start_ < 0 || !options_.allocation_count) return -1;
  return static_cast<long long>(allocations_in_cycles_);
}

std::uint64_t Runtime::faults_total() const {
  std::uint64_t n = 0;
  for (auto f : faults_) n += f;
  return n;
}

std::uint64_t Runtime::overruns_total() const {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < stage_count_; ++k) n += stages_[k].report.timing.overruns();
  return n;
}

void Runtime::begin_event(const char* type) {
  w_->clear();
  w_->begin_object();
  w_->key("type");
  w_->string(type);
  w_->key("seq");
  w_->integer(seq_);
}

void Runtime::begin_frame_event(const char* type) {
  begin_event(type);
  w_->key("cycle");
  w_->integer(static_cast<long long>(cycle_));
  w_->key("frame");
  w_->integer(static_cast<long long>(frame_.number));
}

bool Runtime::emit() {
  w_->end_object();
  if (w_->overflowed() || !hal_.sink->write_line(w_->view())) {
    ++faults_[static_cast<std::size_t>(Fault::kEventLost)];
    return false;
  }
  ++seq_;
  return true;
}

void Runtime::write_object(long label) {
  if (label >= 0 && model_) w_->string(model_->object_names[static_cast<std::size_t>(label)]);
  else w_->null();
}

void Runtime::write_metres(float x, float y, float z) {
  w_->begin_array();
  for (float v : {x, y, z}) w_->number(std::round(v * 1000.0) / 1000.0);
  w_->end_array();
}

void Runtime::fault(Fault kind, const char* status, const char* message) {
  ++faults_[static_cast<std::size_t>(kind)];
  begin_event("fault");
  w_->key("cycle");
  w_->integer(static_cast<long long>(cycle_));
  w_->key("t_us");
  w_->integer(cycle_time_us_);
  w_->key("fault");
  w_->string(kFaultNames[static_cast<std::size_t>(kind)]);
  w_->key("status");
  w_->string(status);
  w_->key("message");
  w_->string(message);
  emit();
}

bool Runtime::cycle() {
  if (ended_) return false;
  if (options_.max_cycles && cycle_ >= options_.max_cycles) return false;
  cycle_time_us_ = static_cast<std::int64_t>(cycle_) * config_.frame_period_us;
  hal_.clock->wait_until(cycle_time_us_);
  frame_ok_ = skeleton_ok_ = truth_ok_ = false;
  const std::size_t allocations_before = options_.allocation_count ? options_.allocation_count() : 0;
  const std::int64_t cycle_start = hal_.perf->now_ns();
  for (std::size_t k = 0; k < stage_count_; ++k) {
    Stage& s = stages_[k];
    if (!s.report.enabled || cycle_ % s.report.divider != 0) continue;
    const std::int64_t t0 = hal_.perf->now_ns();
    (this->*s.fn)();
    s.report.timing.add(hal_.perf->now_ns() - t0);
    if (ended_) break;
  }
  const std::int64_t spent = hal_.perf->now_ns() - cycle_start;
  if (!ended_) {
    cycle_timing_.add(spent);
    const std::int64_t permille = spent / config_.frame_period_us;  // ns / us = thousandths of the period
    if (permille > load_max_permille_) load_max_permille_ = permille;
  }
  if (options_.allocation_count) allocations_in_cycles_ += options_.allocation_count() - allocations_before;
  ++cycle_;
  return !ended_ && !(options_.max_cycles && cycle_ >= options_.max_cycles);
}

bool Runtime::stage_enabled(StageFn fn) const {
  for (std::size_t k = 0; k < stage_count_; ++k) {
    if (stages_[k].fn == fn) return stages_[k].report.enabled;
  }
  return false;
}

void Runtime::run() {
  while (cycle()) {
  }
}

// --- Stages ----------------------------------------------------------------------------------------------

void Runtime::stage_grab() {
  const hal::HalStatus s = hal_.camera->grab(frame_);
  const std::int64_t now = hal_.clock->now_us();
  switch (s) {
    case hal::HalStatus::kOk:
      frame_ok_ = true;
      ++frames_;
      last_frame_clock_us_ = now;
      stall_reported_at_us_ = -1;
      return;
    case hal::HalStatus::kEndOfStream:
      ended_ = true;
      return;
    case hal::HalStatus::kNoFrame: fault(Fault::kFrameMissing, to_string(s), hal_.camera->last_error()); break;
    case hal::HalStatus::kDeviceLost: fault(Fault::kDeviceLost, to_string(s), hal_.camera->last_error()); break;
    case hal::HalStatus::kCorrupt: fault(Fault::kCorruptFile, to_string(s), hal_.camera->last_error()); break;
    case hal::HalStatus::kMissingFile: fault(Fault::kMissingFile, to_string(s), hal_.camera->last_error()); break;
    case hal::HalStatus::kInvalidArgument:
      fault(Fault::kDeviceLost, to_string(s), hal_.camera->last_error());
      break;
  }
  // The watchdog: silent for longer than watchdog_us is a stall, reported once per watchdog period.
  const std::int64_t since = now - last_frame_clock_us_;
  if (since > config_.watchdog_us &&
      (stall_reported_at_us_ < 0 || now - stall_reported_at_us_ >= config_.watchdog_us)) {
    stall_reported_at_us_ = now;
    std::snprintf(message_, sizeof message_, "%s: no frame for %lld us (watchdog %lld us)", hal_.camera->name(),
                  static_cast<long long>(since), static_cast<long long>(config_.watchdog_us));
    fault(Fault::kStalled, "no_frame", message_);
  }
}

void Runtime::stage_grab_person() {
  person_ok_ = false;
  const hal::HalStatus s = hal_.person_camera->grab(person_frame_);
  switch (s) {
    case hal::HalStatus::kOk: person_ok_ = true; return;
    case hal::HalStatus::kEndOfStream: return;  // the table camera's stream ends the run
    case hal::HalStatus::kNoFrame: fault(Fault::kFrameMissing, to_string(s), hal_.person_camera->last_error()); return;
    case hal::HalStatus::kCorrupt: fault(Fault::kCorruptFile, to_string(s), hal_.person_camera->last_error()); return;
    case hal::HalStatus::kMissingFile: fault(Fault::kMissingFile, to_string(s), hal_.person_camera->last_error()); return;
    case hal::HalStatus::kDeviceLost:
    case hal::HalStatus::kInvalidArgument: fault(Fault::kDeviceLost, to_string(s), hal_.person_camera->last_error()); return;
  }
}

void Runtime::stage_check() {
  if (!frame_ok_) return;
  const hal::RgbdFrame& f = frame_;
  if (have_previous_) {
    if (f.device_timestamp == previous_device_ts_) {
      std::snprintf(message_, sizeof message_, "frame %llu: device timestamp %u unchanged from the previous frame",
                    static_cast<unsigned long long>(f.number), f.device_timestamp);
      fault(Fault::kFrozenTimestamp, "corrupt", message_);
    }
    if (f.time_us <= previous_time_us_) {
      std::snprintf(message_, sizeof message_, "frame %llu: time %lld us is not after the previous frame's %lld us",
                    static_cast<unsigned long long>(f.number), static_cast<long long>(f.time_us),
                    static_cast<long long>(previous_time_us_));
      fault(Fault::kTimeNotIncreasing, "corrupt", message_);
    } else if (previous_cycle_ + 1 == cycle_ && 2 * (f.time_us - previous_time_us_) > 3 * config_.frame_period_us) {
      const long long missing = (f.time_us - previous_time_us_ + config_.frame_period_us / 2) /
                                    config_.frame_period_us - 1;
      std::snprintf(message_, sizeof message_, "frame %llu: %lld us after the previous frame, about %lld frames lost",
                    static_cast<unsigned long long>(f.number), static_cast<long long>(f.time_us - previous_time_us_),
                    missing);
      fault(Fault::kFrameGap, "no_frame", message_);
    }
  }
  have_previous_ = true;
  previous_cycle_ = cycle_;
  previous_device_ts_ = f.device_timestamp;
  previous_time_us_ = f.time_us;
  // One pass over the depth: valid pixels, their sum and a position-weighted digest (the frame event's
  // content check: replays compare it). Independent per pixel, so the compiler vectorises it.
  std::uint32_t valid = 0, h = 0;
  std::uint64_t sum = 0;
  for (std::size_t k = 0; k < hal::kPixels; ++k) {
    const std::uint32_t d = f.depth_mm[k];
    valid += d != 0;
    sum += d;
    h += (d + 1) * (static_cast<std::uint32_t>(k) * 2654435761u + 1u);
  }
  valid_pixels_ = valid;
  depth_sum_mm_ = sum;
  depth_digest_ = h;
  if (valid == 0) {
    std::snprintf(message_, sizeof message_, "frame %llu: every depth pixel is no reading",
                  static_cast<unsigned long long>(f.number));
    fault(Fault::kZeroDepth, "corrupt", message_);
  }
  if (f.out_of_range > 0) {
    std::snprintf(message_, sizeof message_, "frame %llu: %u disparity values above 11 bits, read as no reading",
                  static_cast<unsigned long long>(f.number), f.out_of_range);
    fault(Fault::kDepthOutOfRange, "corrupt", message_);
  }
}

void Runtime::stage_skeleton() {
  if (!frame_ok_) return;
  const hal::HalStatus s = hal_.skeleton->read(frame_.number, skeleton_);
  if (s != hal::HalStatus::kOk) {
    fault(Fault::kSkeletonMissing, to_string(s), hal_.skeleton->last_error());
    return;
  }
  for (std::size_t j = 0; j < hal::kJoints; ++j) {
    const auto& p = skeleton_.joints[j];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.confidence)) {
      std::snprintf(message_, sizeof message_, "frame %llu: joint %s is not finite",
                    static_cast<unsigned long long>(frame_.number), hal::kJointNames[j]);
      fault(Fault::kSkeletonInvalid, "corrupt", message_);
      skeleton_.tracked = false;
      return;
    }
  }
  if (person_transform_) {
    for (auto& q : skeleton_.joints) {
      const float p[3] = {q.x, q.y, q.z};
      q.x = person_r_[0] * p[0] + person_r_[1] * p[1] + person_r_[2] * p[2] + person_t_[0];
      q.y = person_r_[3] * p[0] + person_r_[4] * p[1] + person_r_[5] * p[2] + person_t_[1];
      q.z = person_r_[6] * p[0] + person_r_[7] * p[1] + person_r_[8] * p[2] + person_t_[2];
    }
  }
  skeleton_ok_ = true;
}

void Runtime::stage_oracle() {
  if (!frame_ok_) return;
  if (hal_.truth->truth(frame_.number, truth_) != hal::HalStatus::kOk) return;
  truth_ok_ = true;
  // A slice: the person began a new (action, object) subtask. Driven by change rather than by the frame
  // that ends a gesture, so a dropped frame cannot lose a slice.
  if (truth_.subtask_action < 0 || (truth_.subtask_action == last_action_ && truth_.subtask_object == last_object_))
    return;
  last_action_ = truth_.subtask_action;
  last_object_ = truth_.subtask_object;
  const long action = action_map_[static_cast<std::size_t>(truth_.subtask_action)];
  const long object = truth_.subtask_object >= 0 && static_cast<std::size_t>(truth_.subtask_object) < object_map_.size()
                          ? object_map_[static_cast<std::size_t>(truth_.subtask_object)]
                          : -1;
  evidence_.reset(model_->objects(), model_->actions());
  evidence_.set_action(action);
  evidence_.set_object(object);

  begin_frame_event("observation");
  w_->key("perception");
  w_->string("oracle");
  w_->key("source");
  w_->string("truth");
  w_->key("action");
  w_->string(hal::kGestureNames[static_cast<std::size_t>(truth_.subtask_action)]);
  w_->key("object");
  if (truth_.subtask_object >= 0) w_->string(hal_.truth->object_name(static_cast<std::size_t>(truth_.subtask_object)));
  else w_->null();
  emit();

  step_dbn(evidence_);
}

void Runtime::step_dbn(const dbn::Evidence& evidence) {
  last_report_ = recognizer_->observe(evidence);
  const dbn::StepReport& r = last_report_;
  if (r.status != Status::kOk) {
    std::snprintf(message_, sizeof message_, "frame %llu: the task DBN refused the observation: %s",
                  static_cast<unsigned long long>(frame_.number), to_string(r.status));
    fault(Fault::kEvidenceRejected, "invalid_argument", message_);
  }
  w_->clear();
  if (events::write_step_event(*w_, *recognizer_, r, seq_)) {
    if (w_->overflowed() || !hal_.sink->write_line(w_->view())) {
      ++faults_[static_cast<std::size_t>(Fault::kEventLost)];
    } else {
      ++seq_;
    }
  }
  if (r.accepted) {
    ++dbn_.slices;
    dbn_.recognized = r.recognized;
    if (r.recognized >= 0 && dbn_.first_recognized < 0) {
      dbn_.first_recognized = r.recognized;
      dbn_.first_slice = r.t;
    }
    const auto& belief = recognizer_->filter().task_belief();
    dbn_.top = -1;
    dbn_.p_top = 0;
    for (std::size_t t = 0; t < belief.size(); ++t) {
      if (belief[t] > dbn_.p_top) {
        dbn_.p_top = belief[t];
        dbn_.top = static_cast<long>(t);
      }
    }
  }
}

void Runtime::stage_record() {
  if (!frame_ok_) return;
  const hal::HalStatus s = hal_.recorder->write(frame_, skeleton_ok_ ? &skeleton_ : nullptr,
                                                truth_ok_ ? &truth_ : nullptr);
  if (s != hal::HalStatus::kOk) fault(Fault::kRecordFailed, to_string(s), hal_.recorder->last_error());
}

void Runtime::stage_frame_event() {
  if (!frame_ok_ || (frames_ - 1) % config_.frame_event_every != 0) return;
  begin_frame_event("frame");
  w_->key("t_us");
  w_->integer(frame_.time_us);
  w_->key("device_ts");
  w_->integer(frame_.device_timestamp);
  w_->key("valid_depth");
  w_->integer(valid_pixels_);
  w_->key("mean_depth_mm");
  w_->integer(valid_pixels_ ? static_cast<long long>(depth_sum_mm_ / valid_pixels_) : 0);
  w_->key("depth_digest");
  w_->integer(depth_digest_);
  w_->key("rgb");
  w_->boolean(frame_.has_rgb);
  w_->key("skeleton");
  if (skeleton_ok_) {
    w_->begin_object();
    for (std::size_t j = 0; j < hal::kJoints; ++j) {
      w_->key(hal::kJointNames[j]);
      write_metres(skeleton_.joints[j].x, skeleton_.joints[j].y, skeleton_.joints[j].z);
    }
    w_->end_object();
  } else {
    w_->null();
  }
  if (truth_ok_) {
    w_->key("truth");
    w_->begin_object();
    w_->key("gesture");
    w_->string(hal::kGestureNames[static_cast<std::size_t>(truth_.gesture)]);
    w_->key("in_hand");
    if (truth_.in_hand >= 0) w_->string(hal_.truth->object_name(static_cast<std::size_t>(truth_.in_hand)));
    else w_->null();
    w_->end_object();
  }
  emit();
}

// --- The last event --------------------------------------------------------------------------------------

void Runtime::finish(double wall_s) {
  // The stream ended: the gestures still held back by the spotter are reported, and a subtask among them
  // steps the DBN, as if the stream had gone on.
  if (gestures_ && stage_enabled(&Runtime::stage_gestures)) {
    actions::GestureEvent e;
    while (gestures_->flush(e)) {
      on_gesture(e);
      if (stage_enabled(&Runtime::stage_task)) stage_task();
    }
  }
  begin_event("stats");
  w_->key("hal");
  w_->string(options_.hal_name);
  w_->key("perception");
  w_->string(perception());
  w_->key("cycles");
  w_->integer(static_cast<long long>(cycle_));
  w_->key("frames");
  w_->integer(static_cast<long long>(frames_));
  w_->key("faults");
  w_->integer(static_cast<long long>(faults_total()));
  w_->key("fault_counts");
  w_->begin_object();
  for (std::size_t k = 0; k < faults_.size(); ++k) {
    if (faults_[k] == 0) continue;
    w_->key(kFaultNames[k]);
    w_->integer(static_cast<long long>(faults_[k]));
  }
  w_->end_object();
  w_->key("overruns");
  w_->integer(static_cast<long long>(overruns_total()));
  w_->key("allocations_after_start");
  const long long allocs = allocations_after_start();
  if (allocs >= 0) w_->integer(allocs);
  else w_->null();
  w_->key("cycle_us");
  w_->begin_object();
  w_->key("p50");
  w_->integer(cycle_timing_.percentile(0.5));
  w_->key("p99");
  w_->integer(cycle_timing_.percentile(0.99));
  w_->key("max");
  w_->number(std::round(cycle_timing_.max_us() * 10) / 10);
  w_->key("mean");
  w_->number(std::round(cycle_timing_.mean_us() * 10) / 10);
  w_->end_object();
  w_->key("load");
  w_->begin_object();
  w_->key("mean");
  w_->number(std::round(cycle_timing_.mean_us() / static_cast<double>(config_.frame_period_us) * 1000) / 1000);
  w_->key("max");
  w_->number(static_cast<double>(load_max_permille_) / 1000.0);
  w_->end_object();
  w_->key("stages");
  w_->begin_object();
  const double total = static_cast<double>(cycle_timing_.sum_ns());
  for (std::size_t k = 0; k < stage_count_; ++k) {
    const StageReport& s = stages_[k].report;
    w_->key(s.name);
    w_->begin_object();
    w_->key("enabled");
    w_->boolean(s.enabled);
    w_->key("divider");
    w_->integer(s.divider);
    w_->key("budget_us");
    w_->integer(s.timing.budget_us());
    w_->key("runs");
    w_->integer(static_cast<long long>(s.timing.count()));
    w_->key("overruns");
    w_->integer(static_cast<long long>(s.timing.overruns()));
    w_->key("p50_us");
    w_->integer(s.timing.percentile(0.5));
    w_->key("p99_us");
    w_->integer(s.timing.percentile(0.99));
    w_->key("max_us");
    w_->number(std::round(s.timing.max_us() * 10) / 10);
    w_->key("share");
    w_->number(total > 0 ? std::round(static_cast<double>(s.timing.sum_ns()) / total * 1000) / 1000 : 0.0);
    w_->end_object();
  }
  w_->end_object();
  if (dbn_.active) {
    w_->key("task");
    w_->begin_object();
    w_->key("slices");
    w_->integer(static_cast<long long>(dbn_.slices));
    w_->key("recognized");
    if (dbn_.recognized >= 0) w_->string(model_->task_names[static_cast<std::size_t>(dbn_.recognized)]);
    else w_->null();
    w_->key("first_recognized");
    if (dbn_.first_recognized >= 0) w_->string(model_->task_names[static_cast<std::size_t>(dbn_.first_recognized)]);
    else w_->null();
    w_->key("first_slice");
    w_->integer(static_cast<long long>(dbn_.first_slice));
    w_->end_object();
  }
  if (gestures_ || object_recognizer_) {
    const auto count = [this](const char* key, std::size_t v) {
      w_->key(key);
      w_->integer(static_cast<long long>(v));
    };
    w_->key("observations");
    w_->begin_object();
    count("observations", obs_.observations);
    count("scored", obs_.scored);
    count("correct", obs_.correct);
    count("action_correct", obs_.action_correct);
    count("object_correct", obs_.object_correct);
    count("corrected_correct", obs_.corrected_correct);
    count("true_subtasks", obs_.true_subtasks);
    w_->key("accuracy");
    // Right observations over the subtasks really performed: a missed or extra one counts against it.
    const std::size_t denominator = std::max(obs_.true_subtasks, obs_.scored);
    const auto share = [&](std::size_t n) {
      if (denominator > 0) w_->number(std::round(static_cast<double>(n) / static_cast<double>(denominator) * 10000) / 10000);
      else w_->null();
    };
    share(obs_.correct);
    w_->key("corrected_accuracy");
    share(obs_.corrected_correct);
    count("gestures", obs_.gestures);
    count("segmentations", obs_.segmentations);
    count("corrections", obs_.corrections);
    count("inferred", obs_.inferred);
    w_->end_object();
  }
  w_->key("events");
  w_->integer(seq_ + 1);
  w_->key("wall_s");
  w_->number(std::round(wall_s * 1000) / 1000);
  emit();
  hal_.sink->flush();
}

}  // namespace taskrec::loop

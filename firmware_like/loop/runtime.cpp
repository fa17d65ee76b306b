#include "firmware_like/loop/runtime.hpp"

#include <array>
#include <cstdio>

#include "firmware_like/loop/runtime_stages.hpp"

namespace taskrec::loop {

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
  log_.init(hal_.sink);
  data_ = std::make_unique<CycleData>();
  stages_ = std::make_unique<Stages>();
  if (!build(model, error)) return false;
  cycle_timing_.allocate(static_cast<std::uint32_t>(config.frame_period_us));
  cycle_without_camera_timing_.allocate(static_cast<std::uint32_t>(config.frame_period_us));
  buffers_.allocate();
  data_->frame = buffers_.view();
  if (hal_.person_camera) {
    person_buffers_.allocate();
    data_->person_frame = person_buffers_.view();
  }
  cycle_ = 0;
  return true;
}

bool Runtime::build(const io::ModelConfig* model, std::string& error) {
  Stages& s = *stages_;
  const StageContext ctx{&config_, &hal_, model_, &log_};
  const io::PerceptionSettings& ps = config_.perception;
  // Perception only where its stages are in the table: a table without them needs no model files.
  const bool wants_perception = config_.stage("gestures") || config_.stage("objects") || config_.stage("recognize") ||
                                config_.stage("track") || config_.stage("task");
  if (wants_perception && !ps.gestures.empty()) {
    s.gestures = std::make_unique<GesturesStage>();
    if (!s.gestures->init(ctx, ps.gestures, error)) return false;
  }
  if (wants_perception && !ps.objects.empty()) {
    s.objects = std::make_unique<ObjectsStage>();
    if (!s.objects->init(ctx, ps.objects, error)) return false;
    s.objects_clusters.init(*s.objects);
    s.objects_person.init(*s.objects);
    s.recognize.init(ctx, *s.objects);
    s.track = std::make_unique<TrackStage>();
    if (!s.track->init(ctx, error)) return false;
  }
  if (hal_.skeleton_from_depth && !hal_.skeleton) {
    s.depth_skeleton = std::make_unique<DepthSkeletonStage>();
    if (!s.depth_skeleton->init(ctx, error)) return false;
  }
  const bool skeleton = hal_.has_skeleton();
  const bool real = s.gestures && skeleton && model;
  if (model && (hal_.truth || real)) {
    s.dbn.init(ctx, model->model, model->recognition);
    // Truth objects and gestures -> the model's labels; a name the model lacks maps to -1 (its evidence is
    // then `unknown`, reported as such).
    const std::size_t objects = hal_.truth ? hal_.truth->object_count() : 0;
    s.labels.objects = objects < capacity::kMaxObjects ? objects : capacity::kMaxObjects;
    for (std::size_t k = 0; k < s.labels.objects; ++k) {
      s.labels.object[k] = io::find_name(model->model.object_names, hal_.truth->object_name(k));
    }
    for (std::size_t g = 0; g < hal::kGestures; ++g) {
      s.labels.action[g] = io::find_name(model->model.action_names, hal::kGestureNames[g]);
    }
    s.oracle.init(ctx, s.dbn, s.labels);
  }
  if (s.gestures) s.gestures->connect(s.dbn.active());
  if (real) s.task.init(ctx, *s.gestures, s.dbn, s.track.get());
  s.grab.init(ctx);
  s.grab_person.init(ctx);
  s.check.init(ctx);
  s.skeleton.init(ctx);
  s.record.init(ctx);
  s.frame_event.init(ctx);

  // The table: the configuration's rows, in its order, bound to the stages the loop has. A stage is
  // enabled when what it needs is there; real perception, when the loop has it, feeds the DBN, and the
  // oracle only stands in without it.
  struct Known {
    const char* name;
    Stage* stage;
    bool enabled;
    const char* after = nullptr;  // a continuation: the stage whose sequence it carries on
  };
  const bool objects = s.objects && hal_.camera;
  const std::array<Known, 15> known = {{
      {"grab", &s.grab, hal_.camera != nullptr},
      {"grab_person", &s.grab_person, hal_.person_camera != nullptr},
      {"check", &s.check, true},
      {"depth_skeleton", s.depth_skeleton.get(), s.depth_skeleton != nullptr},
      {"skeleton", &s.skeleton, skeleton},
      {"gestures", s.gestures.get(), s.gestures && skeleton},
      {"objects", s.objects.get(), objects},
      {"objects_clusters", &s.objects_clusters, objects, "objects"},
      {"objects_person", &s.objects_person, objects, "objects"},
      {"recognize", &s.recognize, objects},
      {"track", s.track.get(), s.track && hal_.camera && skeleton},
      {"task", &s.task, real},
      {"oracle_perception", &s.oracle, hal_.truth != nullptr && model != nullptr && !real},
      {"record", &s.record, hal_.recorder != nullptr},
      {"frame_event", &s.frame_event, config_.frame_event_every > 0},
  }};
  if (config_.stages.size() > capacity::kMaxStages) {
    error = std::string(config_.path).append(": more stages than kMaxStages");
    return false;
  }
  bool grabs = false;
  for (std::size_t n = 0; n < config_.stages.size(); ++n) {
    const io::StageSetting& row = config_.stages[n];
    const Known* k = nullptr;
    for (const auto& candidate : known) {
      if (row.name == candidate.name) k = &candidate;
    }
    if (!k) {
      std::string list;
      for (const auto& c : known) list.append(list.empty() ? "" : ", ").append(c.name);
      error = std::string(config_.path).append(":").append(std::to_string(row.line)).append(": unknown stage `").append(
          row.name).append("` (the loop has: ").append(list).append(")");
      return false;
    }
    const std::string at = std::string(config_.path).append(":").append(std::to_string(row.line)).append(": stage `")
                               .append(row.name).append("`: ");
    if ((k->after ? std::string(k->after) : std::string()) != row.after) {
      error = at + (k->after ? std::string("must run `after: ").append(k->after).append("`")
                             : std::string("is not a continuation (no `after`)"));
      return false;
    }
    bool added = false;
    if (row.after.empty()) {
      added = scheduler_.add(k->name, k->stage, row.divider, row.offset, row.budget_us, k->enabled);
    } else {
      std::size_t first = 0;
      while (first < n && config_.stages[first].name != row.after) ++first;
      if (first == n) {
        error = at + "`after: " + row.after + "` names no stage listed above it";
        return false;
      }
      added = scheduler_.add_after(k->name, k->stage, first, row.offset, row.budget_us, k->enabled);
    }
    if (!added) {
      error = at + (row.after.empty() ? "`offset` must be below `divider`" : "`offset` must be at least 1");
      return false;
    }
    grabs = grabs || (k->stage == &s.grab && k->enabled);
    if (k->stage == &s.grab || k->stage == &s.grab_person) camera_rows_[camera_row_count_++] = scheduler_.size() - 1;
  }
  if (objects && scheduler_.enabled(s.objects.get()) &&
      !(scheduler_.enabled(&s.objects_clusters) && scheduler_.enabled(&s.objects_person))) {
    error = std::string(config_.path).append(": the stage table has `objects` without its continuations "
                                             "`objects_clusters` and `objects_person` (after: objects), so no "
                                             "segmentation would finish");
    return false;
  }
  if (s.depth_skeleton && !scheduler_.enabled(s.depth_skeleton.get())) {
    error = std::string(config_.path).append(": the HAL has no skeleton source and the stage table no `depth_skeleton` "
                                             "stage to find the joints in the depth");
    return false;
  }
  if (!grabs && options_.max_cycles == 0) {
    error = std::string(config_.path).append(": the stage table has no `grab` stage with a camera, so no stream can "
                                             "end the loop: give a number of cycles (--frames N)");
    return false;
  }
  return true;
}

void Runtime::start() {
  started_ = true;
  allocations_in_cycles_ = 0;
  allocations_at_start_ = options_.allocation_count ? static_cast<long long>(options_.allocation_count()) : -1;
  // The service manager learns that start-up is done; its watchdog is then kicked four times an interval,
  // counted in cycles, so a cycle that never ends stops the kicks.
  watchdog_every_ = 0;
  if (hal_.notifier) {
    hal_.notifier->ready(config_.service_watchdog_us);
    const long long interval_us = hal_.notifier->watchdog_interval_us();
    if (interval_us > 0) {
      const long long every = interval_us / (4 * static_cast<long long>(config_.frame_period_us));
      watchdog_every_ = every > 1 ? static_cast<std::uint64_t>(every) : 1;
    }
  }
}

long long Runtime::allocations_after_start() const {
  if (allocations_at_start_ < 0 || !options_.allocation_count) return -1;
  return static_cast<long long>(allocations_in_cycles_);
}

const DbnSummary& Runtime::dbn() const { return stages_->dbn.summary(); }
const dbn::TaskRecognizer* Runtime::recognizer() const { return stages_->dbn.recognizer(); }

PerceptionCounts Runtime::observations() const {
  const Stages& s = *stages_;
  PerceptionCounts n;
  if (s.gestures) n.gestures = s.gestures->spotted();
  if (s.objects) n.segmentations = s.objects->segmentations();
  n.observations = s.task.observations();
  n.corrections = s.task.corrections();
  n.inferred = s.task.inferred();
  return n;
}

const char* Runtime::last_gesture() const {
  return data_->last_gesture >= 0 && stages_->gestures ? stages_->gestures->name(data_->last_gesture) : "";
}

const char* Runtime::perception() const {
  if (stages_->gestures && stages_->dbn.active() && hal_.has_skeleton()) return "real";
  return stages_->dbn.active() ? "oracle" : "none";
}

bool Runtime::cycle() {
  CycleData& c = *data_;
  if (c.ended) return false;
  if (options_.max_cycles && cycle_ >= options_.max_cycles) return false;
  c.cycle = cycle_;
  c.time_jumped = false;
  const std::int64_t period = config_.frame_period_us;
  c.time_us = static_cast<std::int64_t>(cycle_) * period + c.clock_offset_us;
  // A clock already past the cycle's slot by more than time_jump_us (the process was stopped, or a cycle
  // took that long): one fault, and the cycle clock moves to the clock's slot instead of running the missed
  // cycles back to back.
  const std::int64_t late = hal_.clock->now_us() - c.time_us;
  if (late > config_.time_jump_us) {
    const std::int64_t skip = late / period * period;
    c.clock_offset_us += skip;
    c.time_us += skip;
    std::snprintf(log_.message(), EventLog::kMessageBytes,
                  "cycle %llu: the clock is %lld us past the cycle's slot (time_jump_us %lld): the cycle clock "
                  "resynchronises, %lld cycles skipped",
                  static_cast<unsigned long long>(cycle_), static_cast<long long>(late),
                  static_cast<long long>(config_.time_jump_us), static_cast<long long>(skip / period));
    log_.fault(Fault::kTimeJump, "ok", log_.message(), cycle_, c.time_us);
  }
  hal_.clock->wait_until(c.time_us);
  c.frame_ok = c.skeleton_found = c.skeleton_ok = c.truth_ok = false;
  c.grab_status = c.skeleton_status = hal::HalStatus::kOk;
  const std::size_t allocations_before = options_.allocation_count ? options_.allocation_count() : 0;
  const std::int64_t cycle_start = hal_.perf->now_ns();
  scheduler_.run(c, *hal_.perf);
  if (watchdog_every_ && cycle_ % watchdog_every_ == 0) hal_.notifier->watchdog();
  const std::int64_t spent = hal_.perf->now_ns() - cycle_start;
  if (!c.ended) {
    cycle_timing_.add(spent);
    std::int64_t camera_ns = 0;
    for (std::size_t k = 0; k < camera_row_count_; ++k) camera_ns += scheduler_.row(camera_rows_[k]).last_ns;
    cycle_without_camera_timing_.add(spent - camera_ns);
    const std::int64_t permille = spent / config_.frame_period_us;  // ns / us = thousandths of the period
    if (permille > load_max_permille_) load_max_permille_ = permille;
  }
  if (options_.allocation_count) allocations_in_cycles_ += options_.allocation_count() - allocations_before;
  ++cycle_;
  return !c.ended && !(options_.max_cycles && cycle_ >= options_.max_cycles);
}

void Runtime::run() {
  while (cycle()) {
  }
}

void Runtime::finish(double wall_s) {
  // The stream ended: the gestures still held back by the spotter are reported, and a subtask among them
  // steps the DBN, as if the stream had gone on.
  Stages& s = *stages_;
  CycleData& c = *data_;
  c.cycle = cycle_;
  if (s.gestures && scheduler_.enabled(s.gestures.get())) {
    while (s.gestures->flush(c)) {
      if (scheduler_.enabled(&s.task)) s.task.run(c);
    }
  }
  write_stats(wall_s);
  log_.flush();
  if (hal_.notifier) hal_.notifier->stopping();
}

}  // namespace taskrec::loop

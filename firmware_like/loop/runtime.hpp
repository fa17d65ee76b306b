#pragma once
// The one deterministic loop: init() reads the configuration, builds the stages and binds the scheduler's
// table to them, and allocates every buffer; start() freezes; each cycle waits for its slot on the HAL
// clock, then the scheduler runs the table (loop/scheduler.hpp) over the cycle's data (loop/cycle.hpp).
// Faults are counted and reported as events; nothing allocates after start() (tests/loop proves it with the
// counting operator new). The stages are in firmware_like/stages/; docs/loop.md draws them.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/loop/cycle.hpp"
#include "firmware_like/loop/event_log.hpp"
#include "firmware_like/loop/faults.hpp"
#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"
#include "firmware_like/loop/timing.hpp"
#include "firmware_like/stages/task_dbn.hpp"

namespace taskrec::loop {

struct RuntimeOptions {
  std::uint64_t max_cycles = 0;              // 0: until the stream ends
  std::size_t (*allocation_count)() = nullptr;  // the counting operator new, when linked
  std::string hal_name = "sim";
};

struct Stages;  // the stage components (runtime.cpp)

// What the perception counted: the summary's figures (scoring against a ground truth is outside the loop:
// firmware_like/score/). Each stage reports its own in the `stats` event's row.
struct PerceptionCounts {
  std::size_t observations = 0;   // (action, object) observations given to the DBN (task)
  std::size_t gestures = 0;       // spotted gesture events, control ones included (gestures)
  std::size_t segmentations = 0;  // segmentations begun (objects)
  std::size_t corrections = 0;    // observations whose object the DBN's correction changed (task)
  std::size_t inferred = 0;       // of the observations, inferred releases (task)
};

class Runtime {
 public:
  Runtime();
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // `model` may be null (no task DBN). false with `error` naming the file / stage at fault.
  bool init(const io::RuntimeConfig& config, const io::ModelConfig* model, const HalSet& hal,
            const RuntimeOptions& options, std::string& error);
  void start();
  // One cycle; false once the stream has ended or max_cycles is reached.
  bool cycle();
  // Cycles until the end; then the `stats` event (the last event) with `wall_s` from the caller.
  void run();
  void finish(double wall_s);

  std::uint64_t cycles() const { return cycle_; }
  std::uint64_t frames() const { return data_->frames; }
  std::uint64_t fault_count(Fault f) const { return log_.count(f); }
  std::uint64_t faults_total() const { return log_.total(); }
  std::uint64_t overruns_total() const { return scheduler_.overruns(); }
  std::uint64_t events_written() const { return static_cast<std::uint64_t>(log_.seq()); }
  std::uint64_t events_dropped() const { return log_.dropped(); }
  // Heap allocations inside cycle() since start(); -1 when not counted.
  long long allocations_after_start() const;
  const TimingStats& cycle_timing() const { return cycle_timing_; }
  // The cycle without its camera rows (`grab`, `grab_person`): with the simulator, what the loop itself
  // takes, its camera's rendering left out (the render stands in for a Kinect's USB transfer).
  const TimingStats& cycle_without_camera_timing() const { return cycle_without_camera_timing_; }
  std::size_t stage_count() const { return scheduler_.size(); }
  const StageReport& stage(std::size_t k) const { return scheduler_.row(k); }
  const DbnSummary& dbn() const;
  const dbn::TaskModel* model() const { return model_; }
  bool ended() const { return data_->ended; }
  // What the last cycle saw, for the live view (read between cycles).
  const CycleData& data() const { return *data_; }
  const hal::RgbdFrame& frame() const { return data_->frame; }
  bool frame_ok() const { return data_->frame_ok; }
  const hal::Skeleton& skeleton() const { return data_->skeleton; }
  bool skeleton_ok() const { return data_->skeleton_ok; }
  const hal::RgbdFrame& person_frame() const { return data_->person_frame; }
  bool person_frame_ok() const { return data_->person_ok; }
  const dbn::TaskRecognizer* recognizer() const;
  const io::RuntimeConfig& config() const { return config_; }
  std::size_t scene_count() const { return data_->scene.size(); }
  const scene::SceneObject& scene_object(std::size_t k) const { return data_->scene[k].object; }
  const TrackedObject& tracked() const { return data_->tracked; }
  // The scene object being carried (drawn at the tracker's position, not at its place on the table), or -1.
  long carried_scene() const { return data_->tracked.active ? data_->tracked.scene_index : -1; }
  // What the perception stages gave the task DBN (scoring them against a truth: firmware_like/score/).
  // The perception's counts, gathered from the stages that own them (gestures, objects, task).
  PerceptionCounts observations() const;
  // Every observation's record, read between cycles by the scoring outside the loop.
  const ObservationLog& observed() const { return data_->observed; }
  // The last spotted gesture's name ("" none yet) and the frame it ended at.
  const char* last_gesture() const;
  std::uint64_t last_gesture_frame() const { return data_->last_gesture_frame; }
  // "real" when the gesture and object stages feed the DBN, "oracle" for oracle_perception, "none".
  const char* perception() const;

 private:
  bool build(const io::ModelConfig* model, std::string& error);
  void write_stats(double wall_s);

  io::RuntimeConfig config_;
  HalSet hal_;
  RuntimeOptions options_;
  const dbn::TaskModel* model_ = nullptr;
  EventLog log_;
  Scheduler scheduler_;
  std::unique_ptr<Stages> stages_;
  std::unique_ptr<CycleData> data_;
  hal::FrameBuffers buffers_, person_buffers_;
  TimingStats cycle_timing_;
  TimingStats cycle_without_camera_timing_;
  std::array<std::size_t, capacity::kMaxStages> camera_rows_{};  // the scheduler's rows of the cameras
  std::size_t camera_row_count_ = 0;
  std::int64_t load_max_permille_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t watchdog_every_ = 0;  // cycles between WATCHDOG=1 kicks; 0: no service watchdog
  bool started_ = false;
  long long allocations_at_start_ = -1;
  std::size_t allocations_in_cycles_ = 0;  // inside cycle(): what the app does between cycles is not the loop's
};

}  // namespace taskrec::loop

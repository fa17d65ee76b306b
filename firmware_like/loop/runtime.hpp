#pragma once
// The one deterministic loop (ArduPilot's scheduler, F Prime's rate group): init() reads the configuration
// and allocates every buffer; start() freezes; each cycle waits for its slot on the HAL clock, then runs the
// stage table {name, rate divider, budget} in order, timing every stage. Faults are counted and reported as
// events; nothing allocates after start() (tests/loop proves it with the counting operator new).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/events/json_writer.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/loop/faults.hpp"
#include "firmware_like/loop/timing.hpp"
#include "hal/clock.hpp"
#include "hal/event_sink.hpp"
#include "hal/ground_truth.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/rgbd_camera.hpp"
#include "hal/skeleton_source.hpp"

namespace taskrec::loop {

// The HAL the loop runs on; the binary picks the backends. Null members disable the stages that need them.
struct HalSet {
  hal::RgbdCamera* camera = nullptr;
  hal::SkeletonSource* skeleton = nullptr;
  hal::GroundTruthSource* truth = nullptr;   // the simulator's, or a simulator recording's
  hal::Clock* clock = nullptr;
  const hal::PerfCounter* perf = nullptr;
  hal::EventSink* sink = nullptr;
  hal::RecordingWriter* recorder = nullptr;  // --record
};

struct RuntimeOptions {
  std::uint64_t max_cycles = 0;              // 0: until the stream ends
  std::size_t (*allocation_count)() = nullptr;  // the counting operator new, when linked
  std::string hal_name = "sim";
};

struct StageReport {
  const char* name = "";
  std::uint32_t divider = 1;
  bool enabled = false;
  TimingStats timing;
};

// The objects on the table as the objects stage last saw them (camera frame, metres), labels as indices
// into the task model's objects (-1 unknown).
struct SceneObject {
  float centroid[3] = {0, 0, 0};
  float min[3] = {0, 0, 0}, max[3] = {0, 0, 0};
  std::uint32_t points = 0;
  long label = -1;
  float p = 0;
};

struct TrackedObject {
  bool active = false;
  float position[3] = {0, 0, 0};
  long label = -1;
  float p = 0;
};

struct DbnSummary {
  bool active = false;
  std::size_t slices = 0;
  long recognized = -1;          // the task recognised at the end, -1 none
  long first_recognized = -1;    // the first task ever recognised, and its slice
  std::size_t first_slice = 0;
  double p_top = 0;              // the most probable task's probability at the end
  long top = -1;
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
  std::uint64_t frames() const { return frames_; }
  std::uint64_t fault_count(Fault f) const { return faults_[static_cast<std::size_t>(f)]; }
  std::uint64_t faults_total() const;
  std::uint64_t overruns_total() const;
  std::uint64_t events_written() const { return static_cast<std::uint64_t>(seq_); }
  // Heap allocations inside cycle() since start(); -1 when not counted.
  long long allocations_after_start() const;
  const TimingStats& cycle_timing() const { return cycle_timing_; }
  std::size_t stage_count() const { return stage_count_; }
  const StageReport& stage(std::size_t k) const { return stages_[k].report; }
  const DbnSummary& dbn() const { return dbn_; }
  const dbn::TaskModel* model() const { return model_; }
  bool ended() const { return ended_; }
  // What the last cycle saw, for the live view (read between cycles).
  const hal::RgbdFrame& frame() const { return frame_; }
  bool frame_ok() const { return frame_ok_; }
  const hal::Skeleton& skeleton() const { return skeleton_; }
  bool skeleton_ok() const { return skeleton_ok_; }
  const dbn::TaskRecognizer* recognizer() const { return recognizer_.get(); }
  const io::RuntimeConfig& config() const { return config_; }
  std::size_t scene_count() const { return scene_count_; }
  const SceneObject& scene_object(std::size_t k) const { return scene_[k]; }
  const TrackedObject& tracked() const { return tracked_; }

 private:
  using StageFn = void (Runtime::*)();
  struct Stage {
    StageReport report;
    StageFn fn = nullptr;
  };
  void stage_grab();
  void stage_check();
  void stage_skeleton();
  void stage_oracle();
  void stage_record();
  void stage_frame_event();

  void fault(Fault kind, const char* status, const char* message);
  void begin_event(const char* type);  // clears the writer, opens the object, writes type and seq
  void begin_frame_event(const char* type);  // begin_event, then the cycle and frame numbers
  bool emit();                         // closes the object and writes the line; seq advances on success

  io::RuntimeConfig config_;
  HalSet hal_;
  RuntimeOptions options_;
  std::array<Stage, capacity::kMaxStages> stages_{};
  std::size_t stage_count_ = 0;
  TimingStats cycle_timing_;
  std::int64_t load_max_permille_ = 0;

  hal::FrameBuffers buffers_;
  hal::RgbdFrame frame_;
  hal::Skeleton skeleton_;
  hal::GroundTruth truth_;
  bool frame_ok_ = false, skeleton_ok_ = false, truth_ok_ = false;
  bool ended_ = false, started_ = false;
  std::uint64_t cycle_ = 0, frames_ = 0;
  std::int64_t cycle_time_us_ = 0;
  // The watchdog and the timestamp checks.
  bool have_previous_ = false;
  std::uint64_t previous_cycle_ = 0;
  std::uint32_t previous_device_ts_ = 0;
  std::int64_t previous_time_us_ = 0;
  std::int64_t last_frame_clock_us_ = 0;
  std::int64_t stall_reported_at_us_ = -1;
  // Per-frame digest for the frame event (computed by `check`).
  std::uint32_t valid_pixels_ = 0;
  std::uint32_t depth_digest_ = 0;
  std::uint64_t depth_sum_mm_ = 0;

  // The task DBN fed by oracle perception.
  const dbn::TaskModel* model_ = nullptr;
  std::unique_ptr<dbn::TaskRecognizer> recognizer_;
  dbn::Evidence evidence_;
  std::vector<long> object_map_;  // scene object index -> model object label
  std::array<long, hal::kGestures> action_map_{};
  int last_action_ = -1, last_object_ = -1;
  DbnSummary dbn_;
  std::array<SceneObject, capacity::kMaxClusters> scene_{};
  std::size_t scene_count_ = 0;
  TrackedObject tracked_;

  std::array<std::uint64_t, static_cast<std::size_t>(Fault::kCount)> faults_{};
  std::vector<char> line_;
  std::unique_ptr<events::JsonWriter> w_;
  long long seq_ = 0;
  long long allocations_at_start_ = -1;
  std::size_t allocations_in_cycles_ = 0;  // counted inside cycle(): what the app does between cycles is not the loop's
  char message_[capacity::kMaxMessageBytes] = {};
};

}  // namespace taskrec::loop

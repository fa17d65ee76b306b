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
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "algo/objects/tracker.hpp"
#include "firmware_like/actions/gesture_stage.hpp"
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
  // The person camera (config `person_camera:`): grabbed by `grab_person`; the skeleton source is then in
  // its frame, and the loop brings the joints into the table camera's frame.
  hal::RgbdCamera* person_camera = nullptr;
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
  float top[3] = {0, 0, 0};  // the centre of its top surface: where a hand takes it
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

// The observations the perception stages gave the task DBN, scored against the simulator's ground truth
// (when the HAL has one): an observation is right when its most probable action and object are the true
// subtask's at the middle frame of the gesture.
struct ObservationSummary {
  std::size_t observations = 0;   // (action, object) observations formed from spotted gestures
  std::size_t scored = 0;         // of them, with a ground truth to compare with
  std::size_t correct = 0;
  std::size_t action_correct = 0, object_correct = 0;
  std::size_t corrected_correct = 0;  // right after the DBN's correction of the action and the object
  std::size_t true_subtasks = 0;  // subtask gestures the person really performed (ground truth)
  std::size_t gestures = 0;       // spotted gesture events (every gesture, control ones included)
  std::size_t segmentations = 0;  // runs of segmentation and recognition (first cycle, point gestures)
  std::size_t corrections = 0;    // observations whose object the DBN's correction changed
  std::size_t inferred = 0;       // of the observations, releases inferred from a take with the hand full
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
  static constexpr std::size_t kHandRing = 256;  // frames of right-hand positions: longer than a gesture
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
  const hal::RgbdFrame& person_frame() const { return person_frame_; }
  bool person_frame_ok() const { return person_ok_; }
  const dbn::TaskRecognizer* recognizer() const { return recognizer_.get(); }
  const io::RuntimeConfig& config() const { return config_; }
  std::size_t scene_count() const { return scene_.count; }
  const SceneObject& scene_object(std::size_t k) const { return scene_.objects[k]; }
  const TrackedObject& tracked() const { return tracked_; }
  // The scene object being carried (drawn at the tracker's position, not at its place on the table), or -1.
  long carried_scene() const { return tracked_.active ? tracked_scene_ : -1; }
  const ObservationSummary& observations() const { return obs_; }
  // The last spotted gesture's name ("" none yet) and the frame it ended at.
  const char* last_gesture() const { return last_gesture_ >= 0 && gestures_ ? gestures_->name(last_gesture_) : ""; }
  std::uint64_t last_gesture_frame() const { return last_gesture_frame_; }
  // "real" when the gesture and object stages feed the DBN, "oracle" for oracle_perception, "none".
  const char* perception() const;

 private:
  using StageFn = void (Runtime::*)();
  struct Stage {
    StageReport report;
    StageFn fn = nullptr;
  };
  bool stage_enabled(StageFn fn) const;
  void stage_grab();
  void stage_grab_person();
  void stage_check();
  void stage_skeleton();
  void stage_oracle();
  void stage_gestures();
  void stage_objects();
  void stage_recognize();
  void stage_track();
  void stage_task();
  // One observation: its event (scored against the truth of frames [start, end] when there is one), the DBN's
  // step, the corrected labels fed back, a release's bookkeeping. `inferred`: not from a spotted gesture.
  // `put_down`: where a release put the object, when known (seen there), else the arm's farthest stretch.
  void observe(const dbn::Evidence& evidence, std::uint64_t start, std::uint64_t end, bool inferred,
               const float* put_down = nullptr);
  void infer_release(std::uint64_t before, const float* put_down);
  // The hand is thought to hold an object: followed by the tracker, or held by label (held_p_).
  bool hand_full() const { return tracked_.active || holding_; }
  // A rest check requested, running or answered is dropped (the hand took or released something since).
  void cancel_rest_check();
  void stage_record();
  bool init_perception(const io::ModelConfig* model, std::string& error);
  void on_gesture(const actions::GestureEvent& e);
  void start_tracking(std::size_t scene_index, const float* shift);
  long reached_object(std::uint64_t from, std::uint64_t to, std::uint64_t& at) const;
  bool farthest_stretch(std::uint64_t from, std::uint64_t to, std::uint64_t& at) const;
  void stop_tracking();
  std::size_t gather_track_points();
  void emit_objects_event();
  void emit_tracked_event(const objects::TrackEstimate& e);
  void step_dbn(const dbn::Evidence& evidence);
  void stage_frame_event();

  void fault(Fault kind, const char* status, const char* message);
  void begin_event(const char* type);  // clears the writer, opens the object, writes type and seq
  void begin_frame_event(const char* type);  // begin_event, then the cycle and frame numbers
  bool emit();                         // closes the object and writes the line; seq advances on success
  void write_object(long label);       // the model's object name, or null
  void write_metres(float x, float y, float z);  // [x,y,z] rounded to 1 mm

  io::RuntimeConfig config_;
  HalSet hal_;
  RuntimeOptions options_;
  std::array<Stage, capacity::kMaxStages> stages_{};
  std::size_t stage_count_ = 0;
  TimingStats cycle_timing_;
  std::int64_t load_max_permille_ = 0;

  hal::FrameBuffers buffers_;
  hal::RgbdFrame frame_;
  hal::FrameBuffers person_buffers_;
  hal::RgbdFrame person_frame_;
  bool person_ok_ = false;
  bool person_transform_ = false;
  float person_r_[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, person_t_[3] = {0, 0, 0};  // p_table = R p_person + t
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
  dbn::StepReport last_report_{};
  TrackedObject tracked_;

  // Real perception (issues 4-6): gestures -> actions, segmentation + SVM -> objects, the tracker.
  using ObjectRow = std::array<double, capacity::kMaxObjects>;  // probabilities over the model's objects
  std::unique_ptr<runtime::GestureStage> gestures_;
  std::vector<long> gesture_action_;       // gesture model -> model action, -1 for control gestures
  int point_gesture_ = -1;                 // the recognition signal
  // The hand rests while it is thought to hold an object: frames it has stayed still, up to
  // kRestCheckFrames; then the table is segmented once more (check_held_), and if the held object is back
  // on it, away from the hand, its release (which the spotter missed) is inferred (release_seen_).
  std::uint32_t rest_frames_ = 0;
  bool check_held_ = false, held_checked_ = false, release_seen_ = false;
  bool seg_check_held_ = false;  // the running segmentation answers a rest check
  float put_down_at_[3] = {0, 0, 0};  // where the check found the held object
  long take_action_ = -1, release_action_ = -1;  // the model's take and release
  std::unique_ptr<objects::Segmenter> segmenter_;
  std::unique_ptr<objects::ObjectRecognizer> object_recognizer_;
  std::unique_ptr<objects::Tracker> tracker_;
  std::vector<long> svm_to_model_;         // SVM class -> model object
  std::vector<float> points_;              // the frame's organised cloud, 3 per pixel
  // The segmentation runs over three cycles (points and voxels; plane and clusters; colours and the
  // person's clusters), so that no cycle carries all of it: the phase, and the first cycle's colour image
  // and skeleton, which the third uses.
  int seg_phase_ = 0;
  std::vector<std::uint8_t> seg_rgb_;
  bool seg_has_rgb_ = false, seg_skeleton_ok_ = false;
  hal::Skeleton seg_skeleton_{};
  std::uint64_t seg_frame_ = 0;
  Status seg_status_ = Status::kOk;
  bool recognize_wait_ = false;  // the staged clusters are recognised from the cycle after the segmentation
  std::vector<float> track_points_;        // the tracker's window of the frame
  // The objects on the table: their boxes, class probabilities, and shapes (relative to the centre, for
  // starting the tracker on them later). `scene_` is the last complete one, `staged_` the one being
  // recognised; fixed arrays, so publishing one is a copy.
  struct Scene {
    std::array<SceneObject, capacity::kMaxClusters> objects{};
    std::array<ObjectRow, capacity::kMaxClusters> p{};
    std::array<std::array<float, 3 * capacity::kMaxTemplatePoints>, capacity::kMaxClusters> templates{};
    std::array<std::size_t, capacity::kMaxClusters> template_count{};
    std::size_t count = 0;
  };
  std::unique_ptr<Scene> scene_ptr_ = std::make_unique<Scene>(), staged_ptr_ = std::make_unique<Scene>();
  Scene& scene_ = *scene_ptr_;
  Scene& staged_ = *staged_ptr_;
  std::array<bool, capacity::kMaxClusters> is_body_{};
  bool recognizing_ = false;
  std::size_t next_cluster_ = 0;
  ObjectRow tracked_p_{};
  // What the hand holds since its take, as the DBN corrected it (the paper's feedback): the object of a pour,
  // a cut or the release when the tracker follows nothing (an object the sensor hardly sees, like the
  // paper's knife, or one it lost). Cleared by the release and by the next take.
  ObjectRow held_p_{};
  bool holding_ = false;
  std::uint64_t last_observed_end_ = 0;  // the last frame of the last observation's gesture
  long tracked_scene_ = -1;                // the scene object being carried, -1 none (or unknown)
  long released_scene_ = -1;               // just put down: not taken again before the hand leaves it
  std::uint32_t lost_frames_ = 0;
  bool segment_requested_ = true;          // the first cycle, then each point gesture
  bool hand_ok_ = false;
  float hand_[3] = {0, 0, 0};
  bool has_pending_ = false;
  int last_gesture_ = -1;
  std::uint64_t last_gesture_frame_ = 0;
  actions::GestureEvent pending_{};
  // The simulator's truth of recent frames, to score observations at the middle of their gesture.
  struct TruthRow {
    std::uint64_t frame = ~0ull;
    int gesture = -1, object = -1;
  };
  std::vector<TruthRow> truth_ring_;
  struct HandRow {
    std::uint64_t frame = ~0ull;
    bool ok = false, u_ok = false, torso_ok = false;
    float p[3] = {0, 0, 0};
    float u[3] = {0, 0, 0};  // unit forearm direction
    float torso[3] = {0, 0, 0};
    bool object_ok = false;  // the tracked object's position at this frame
    float object[3] = {0, 0, 0};
  };
  std::vector<HandRow> hand_ring_;
  int last_true_action_ = -1, last_true_object_ = -1;
  ObservationSummary obs_;

  std::array<std::uint64_t, static_cast<std::size_t>(Fault::kCount)> faults_{};
  std::vector<char> line_;
  std::unique_ptr<events::JsonWriter> w_;
  long long seq_ = 0;
  long long allocations_at_start_ = -1;
  std::size_t allocations_in_cycles_ = 0;  // counted inside cycle(): what the app does between cycles is not the loop's
  char message_[capacity::kMaxMessageBytes] = {};
};

}  // namespace taskrec::loop

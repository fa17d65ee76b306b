#pragma once
// task: a spotted take, release, pour or cut becomes the DBN's observation, with the object of Algorithm 1
// (a take's: the object reached at the arm's farthest stretch, then tracked; the others: the tracked or
// held object); a missed release is inferred first. Writes the `observation` and `step` events and feeds
// the DBN's correction back to the tracked and the held object.
// oracle_perception: without real perception, the simulator's true (action, object) at each new subtask.
#include <array>
#include <cstdint>

#include "algo/dbn/evidence.hpp"
#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"
#include "firmware_like/stages/gestures_stage.hpp"
#include "firmware_like/stages/task_dbn.hpp"
#include "firmware_like/stages/track_stage.hpp"

namespace taskrec::loop {

// Truth indices (hal::Gesture, the source's objects) as the model's labels.
struct TruthLabels {
  std::array<long, hal::kGestures> action{};
  std::array<long, capacity::kMaxObjects> object{};
  std::size_t objects = 0;
};

class TaskStage final : public Stage {
 public:
  // `track` may be null (no tracker).
  void init(const StageContext& ctx, const GesturesStage& gestures, TaskDbn& dbn, TrackStage* track);
  void run(CycleData& c) override;
  // Observations given to the DBN so far; of them, inferred releases, and those whose object the DBN's
  // correction changed.
  std::size_t observations() const { return observations_; }
  std::size_t inferred() const { return inferred_; }
  std::size_t corrections() const { return corrections_; }
  void report(events::JsonWriter& w) const override;

 private:
  // One observation of frames [start, end]: its event and its record (CycleData::observed), the DBN's step,
  // the corrected labels fed back, a release's bookkeeping. `put_down`: where a release put the object, when seen.
  void observe(CycleData& c, const dbn::Evidence& evidence, std::uint64_t start, std::uint64_t end, bool inferred,
               const Vec3* put_down);
  // A release the spotter missed, observed over the frames since the last observation up to `before`.
  void infer_release(CycleData& c, std::uint64_t before, const Vec3* put_down);
  void stop_tracking(CycleData& c) {
    if (track_) track_->stop(c);
  }

  StageContext ctx_;
  const GesturesStage* gestures_ = nullptr;
  TaskDbn* dbn_ = nullptr;
  TrackStage* track_ = nullptr;
  long take_ = -1, release_ = -1;        // the model's take and release
  std::uint64_t last_observed_end_ = 0;  // the last frame of the last observation
  std::size_t observations_ = 0, inferred_ = 0, corrections_ = 0;
};

class OracleStage final : public Stage {
 public:
  void init(const StageContext& ctx, TaskDbn& dbn, const TruthLabels& labels);
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
  TaskDbn* dbn_ = nullptr;
  const TruthLabels* labels_ = nullptr;
  int last_action_ = -1, last_object_ = -1;
  dbn::Evidence evidence_;
};

}  // namespace taskrec::loop

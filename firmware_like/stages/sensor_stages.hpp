#pragma once
// The sensor stages: grab (the table camera's frame, the watchdog), grab_person (the person camera's),
// check (timestamps, empty and out-of-range depth, the depth digest) and skeleton (the joints, checked, in
// the table camera's frame). Each owns its state; statuses become faults.
#include <cstdint>

#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"
#include "hal/common/camera_pose.hpp"

namespace taskrec::loop {

class GrabStage final : public Stage {
 public:
  void init(const StageContext& ctx) { ctx_ = ctx; }
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
  std::int64_t last_frame_clock_us_ = 0;
  std::int64_t stall_reported_at_us_ = -1;
};

class GrabPersonStage final : public Stage {
 public:
  void init(const StageContext& ctx) { ctx_ = ctx; }
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
};

class CheckStage final : public Stage {
 public:
  void init(const StageContext& ctx) { ctx_ = ctx; }
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
  bool have_previous_ = false;
  std::uint64_t previous_cycle_ = 0;
  std::uint32_t previous_device_ts_ = 0;
  std::int64_t previous_time_us_ = 0;
};

// skeleton: the HAL skeleton source's joints for the frame, or those depth_skeleton found; NaN or infinite
// joints are a fault.
class SkeletonStage final : public Stage {
 public:
  // With a person camera, the joints are brought from its frame into the table camera's.
  void init(const StageContext& ctx);
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
  bool person_transform_ = false;
  hal::RigidTransform table_from_person_;
};

// record: --record DIR, the frame, skeleton and truth in fakenect's format, and the stream's faults.
class RecordStage final : public Stage {
 public:
  void init(const StageContext& ctx) { ctx_ = ctx; }
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
  char message_[EventLog::kMessageBytes] = {};
};

// frame_event: a `frame` event every `loop.frame_event_every` frames.
class FrameEventStage final : public Stage {
 public:
  void init(const StageContext& ctx) { ctx_ = ctx; }
  void run(CycleData& c) override;

 private:
  StageContext ctx_;
};

// The message of a skeleton whose joint `c.bad_joint` is not finite (live, and as recorded for a replay).
void invalid_joint_message(const CycleData& c, char* out, std::size_t n);

// The simulator's truth of the cycle's frame, read once by the first stage that needs it.
void read_truth(const HalSet& hal, CycleData& c);

}  // namespace taskrec::loop

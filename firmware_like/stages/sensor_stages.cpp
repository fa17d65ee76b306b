#include "firmware_like/stages/sensor_stages.hpp"

#include <cmath>
#include <cstdio>

namespace taskrec::loop {

void invalid_joint_message(const CycleData& c, char* out, std::size_t n) {
  std::snprintf(out, n, "frame %llu: joint %s is not finite", static_cast<unsigned long long>(c.frame.number),
                hal::kJointNames[c.bad_joint]);
}

void read_truth(const HalSet& hal, CycleData& c) {
  if (hal.truth && !c.truth_ok) c.truth_ok = hal.truth->truth(c.frame.number, c.truth) == hal::HalStatus::kOk;
}

void GrabStage::run(CycleData& c) {
  hal::RgbdCamera& camera = *ctx_.hal->camera;
  EventLog& log = *ctx_.log;
  const hal::HalStatus s = camera.grab(c.frame);
  c.grab_status = s;
  const std::int64_t now = ctx_.hal->clock->now_us();
  const auto fault = [&](Fault f) { log.fault(f, to_string(s), camera.last_error(), c.cycle, c.time_us); };
  switch (s) {
    case hal::HalStatus::kOk: {
      c.frame_ok = true;
      ++c.frames;
      stall_reported_at_us_ = -1;
      // A frame far ahead of the cycle's slot (a recording's time jumps; a device's frame after the process
      // was stopped): one fault, and the cycle clock follows the stream from this frame on, rather than
      // waiting cycle by cycle for the stream to come back within reach, or running the missed cycles.
      const std::int64_t ahead = c.frame.time_us - c.time_us;
      if (ahead > ctx_.config->time_jump_us) {
        std::snprintf(log.message(), EventLog::kMessageBytes,
                      "frame %llu: its time %lld us is %lld us ahead of the cycle's slot (time_jump_us %lld): the "
                      "cycle clock resynchronises to it",
                      static_cast<unsigned long long>(c.frame.number), static_cast<long long>(c.frame.time_us),
                      static_cast<long long>(ahead), static_cast<long long>(ctx_.config->time_jump_us));
        log.fault(Fault::kTimeJump, "ok", log.message(), c.cycle, c.time_us);
        c.clock_offset_us += c.frame.time_us - c.time_us;
        c.time_us = c.frame.time_us;
        c.time_jumped = true;
        ctx_.hal->clock->resync(c.time_us);
      }
      last_frame_clock_us_ = ctx_.hal->clock->now_us();
      return;
    }
    case hal::HalStatus::kEndOfStream:
      c.ended = true;
      return;
    case hal::HalStatus::kNoFrame: fault(Fault::kFrameMissing); break;
    case hal::HalStatus::kDeviceLost: fault(Fault::kDeviceLost); break;
    case hal::HalStatus::kCorrupt: fault(Fault::kCorruptFile); break;
    case hal::HalStatus::kMissingFile: fault(Fault::kMissingFile); break;
    case hal::HalStatus::kInvalidArgument: fault(Fault::kDeviceLost); break;
  }
  // The watchdog: silent for longer than watchdog_us is a stall, reported once per watchdog period.
  const std::int64_t since = now - last_frame_clock_us_;
  const std::int64_t watchdog = ctx_.config->watchdog_us;
  if (since > watchdog && (stall_reported_at_us_ < 0 || now - stall_reported_at_us_ >= watchdog)) {
    stall_reported_at_us_ = now;
    std::snprintf(log.message(), EventLog::kMessageBytes, "%s: no frame for %lld us (watchdog %lld us)",
                  camera.name(), static_cast<long long>(since), static_cast<long long>(watchdog));
    log.fault(Fault::kStalled, "no_frame", log.message(), c.cycle, c.time_us);
  }
}

void GrabPersonStage::run(CycleData& c) {
  hal::RgbdCamera& camera = *ctx_.hal->person_camera;
  c.person_ok = false;
  const hal::HalStatus s = camera.grab(c.person_frame);
  const auto fault = [&](Fault f) { ctx_.log->fault(f, to_string(s), camera.last_error(), c.cycle, c.time_us); };
  switch (s) {
    case hal::HalStatus::kOk: c.person_ok = true; return;
    case hal::HalStatus::kEndOfStream: return;  // the table camera's stream ends the run
    case hal::HalStatus::kNoFrame: fault(Fault::kFrameMissing); return;
    case hal::HalStatus::kCorrupt: fault(Fault::kCorruptFile); return;
    case hal::HalStatus::kMissingFile: fault(Fault::kMissingFile); return;
    case hal::HalStatus::kDeviceLost:
    case hal::HalStatus::kInvalidArgument: fault(Fault::kDeviceLost); return;
  }
}

void CheckStage::run(CycleData& c) {
  if (!c.frame_ok) return;
  EventLog& log = *ctx_.log;
  const hal::RgbdFrame& f = c.frame;
  const std::int64_t period = ctx_.config->frame_period_us;
  char* m = log.message();
  constexpr std::size_t n = EventLog::kMessageBytes;
  const auto frame = static_cast<unsigned long long>(f.number);
  if (have_previous_) {
    if (f.device_timestamp == previous_device_ts_) {
      std::snprintf(m, n, "frame %llu: device timestamp %u unchanged from the previous frame", frame,
                    f.device_timestamp);
      log.fault(Fault::kFrozenTimestamp, "corrupt", m, c.cycle, c.time_us);
    }
    if (f.time_us <= previous_time_us_) {
      std::snprintf(m, n, "frame %llu: time %lld us is not after the previous frame's %lld us", frame,
                    static_cast<long long>(f.time_us), static_cast<long long>(previous_time_us_));
      log.fault(Fault::kTimeNotIncreasing, "corrupt", m, c.cycle, c.time_us);
    } else if (!c.time_jumped && previous_cycle_ + 1 == c.cycle && 2 * (f.time_us - previous_time_us_) > 3 * period) {
      const long long missing = (f.time_us - previous_time_us_ + period / 2) / period - 1;
      std::snprintf(m, n, "frame %llu: %lld us after the previous frame, about %lld frames lost", frame,
                    static_cast<long long>(f.time_us - previous_time_us_), missing);
      log.fault(Fault::kFrameGap, "no_frame", m, c.cycle, c.time_us);
    }
  }
  have_previous_ = true;
  previous_cycle_ = c.cycle;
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
  c.digest.valid_pixels = valid;
  c.digest.sum_mm = sum;
  c.digest.digest = h;
  if (valid == 0) {
    std::snprintf(m, n, "frame %llu: every depth pixel is no reading", frame);
    log.fault(Fault::kZeroDepth, "corrupt", m, c.cycle, c.time_us);
  }
  if (f.out_of_range > 0) {
    std::snprintf(m, n, "frame %llu: %u disparity values above 11 bits, read as no reading", frame, f.out_of_range);
    log.fault(Fault::kDepthOutOfRange, "corrupt", m, c.cycle, c.time_us);
  }
}

void SkeletonStage::init(const StageContext& ctx) {
  ctx_ = ctx;
  const io::RuntimeConfig& config = *ctx.config;
  person_transform_ = ctx.hal->person_camera != nullptr && config.person_camera.present;
  if (person_transform_) table_from_person_ = hal::table_from(config.table_camera(), config.person_camera.pose());
}

void SkeletonStage::run(CycleData& c) {
  if (!c.frame_ok) return;
  EventLog& log = *ctx_.log;
  if (hal::SkeletonSource* source = ctx_.hal->skeleton) {
    const hal::HalStatus s = source->read(c.frame.number, c.skeleton);
    c.skeleton_status = s;
    // kCorrupt: a source that found the joints malformed (a replay of a live skeleton_invalid says so).
    if (s != hal::HalStatus::kOk) {
      log.fault(s == hal::HalStatus::kCorrupt ? Fault::kSkeletonInvalid : Fault::kSkeletonMissing, to_string(s),
                source->last_error(), c.cycle, c.time_us);
      return;
    }
  } else if (!c.skeleton_found) {
    // The depth skeleton had no frame to look at (the person camera's grab failed).
    c.skeleton_status = hal::HalStatus::kNoFrame;
    std::snprintf(log.message(), EventLog::kMessageBytes, "depth skeleton: no frame of the %s camera for frame %llu",
                  ctx_.hal->person_camera ? "person" : "table", static_cast<unsigned long long>(c.frame.number));
    log.fault(Fault::kSkeletonMissing, "no_frame", log.message(), c.cycle, c.time_us);
    return;
  }
  for (std::size_t j = 0; j < hal::kJoints; ++j) {
    const auto& p = c.skeleton.joints[j];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.confidence)) {
      c.skeleton_status = hal::HalStatus::kCorrupt;
      c.bad_joint = static_cast<std::uint8_t>(j);
      invalid_joint_message(c, log.message(), EventLog::kMessageBytes);
      log.fault(Fault::kSkeletonInvalid, "corrupt", log.message(), c.cycle, c.time_us);
      c.skeleton.tracked = false;
      return;
    }
  }
  if (person_transform_) {
    for (auto& q : c.skeleton.joints) {
      const Vec3 p = table_from_person_.apply({q.x, q.y, q.z});
      q.x = p.x;
      q.y = p.y;
      q.z = p.z;
    }
  }
  c.skeleton_ok = true;
}

void RecordStage::run(CycleData& c) {
  hal::RecordingWriter& recorder = *ctx_.hal->recorder;
  // The stream's faults go into the recording too, so that its replay reports what happened live.
  hal::HalStatus s = hal::HalStatus::kOk;
  if (!c.frame_ok) {
    if (c.grab_status != hal::HalStatus::kOk && c.grab_status != hal::HalStatus::kEndOfStream)
      s = recorder.write_camera_fault(c.time_us, c.grab_status, ctx_.hal->camera->last_error());
  } else {
    s = recorder.write(c.frame, c.skeleton_ok ? &c.skeleton : nullptr, c.truth_ok ? &c.truth : nullptr);
    if (s == hal::HalStatus::kOk && c.skeleton_status != hal::HalStatus::kOk) {
      char* m = message_;
      if (c.skeleton_status == hal::HalStatus::kCorrupt) invalid_joint_message(c, m, sizeof message_);
      else std::snprintf(m, sizeof message_, "%s", ctx_.hal->skeleton->last_error());
      s = recorder.write_skeleton_fault(c.frame.number, c.skeleton_status, m);
    }
  }
  if (s != hal::HalStatus::kOk) ctx_.log->fault(Fault::kRecordFailed, to_string(s), recorder.last_error(), c.cycle, c.time_us);
}

void FrameEventStage::run(CycleData& c) {
  if (!c.frame_ok || (c.frames - 1) % ctx_.config->frame_event_every != 0) return;
  events::FrameEvent e;
  e.cycle = c.cycle;
  e.frame = c.frame.number;
  e.t_us = c.frame.time_us;
  e.device_ts = c.frame.device_timestamp;
  e.valid_depth = c.digest.valid_pixels;
  e.mean_depth_mm = c.digest.valid_pixels ? static_cast<long long>(c.digest.sum_mm / c.digest.valid_pixels) : 0;
  e.depth_digest = c.digest.digest;
  e.rgb = c.frame.has_rgb;
  e.skeleton = c.skeleton_ok ? &c.skeleton : nullptr;
  if (c.truth_ok) {
    e.has_truth = true;
    e.truth_gesture = hal::kGestureNames[static_cast<std::size_t>(c.truth.gesture)];
    if (c.truth.in_hand >= 0) e.truth_in_hand = ctx_.hal->truth->object_name(static_cast<std::size_t>(c.truth.in_hand));
  }
  ctx_.log->emit(e);
}

}  // namespace taskrec::loop

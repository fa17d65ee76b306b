#pragma once
// The faults the loop counts and reports: each is a `fault` event with its kind, status and message, and a
// count in the final `stats` event. A fault never stops the loop; only the end of a recording or scenario
// (or --frames) does.
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"

namespace taskrec::loop {

enum class Fault : std::uint8_t {
  kFrameMissing = 0,   // a cycle without a frame (dropped, or the device did not deliver in time)
  kFrameGap,           // a frame whose time is more than 1.5 periods after the previous cycle's frame
  kStalled,            // the device delivered nothing for longer than the watchdog
  kDeviceLost,         // the device vanished or could not be opened (reconnection is attempted)
  kCorruptFile,        // a malformed or truncated recording file
  kMissingFile,        // a file the recording lists is absent
  kFrozenTimestamp,    // the device timestamp did not change from the previous frame
  kTimeNotIncreasing,  // the frame's time is not after the previous frame's
  kZeroDepth,          // every depth pixel is no reading
  kDepthOutOfRange,    // disparity values above 11 bits
  kSkeletonMissing,    // the skeleton source had nothing for the frame
  kSkeletonInvalid,    // NaN or infinite joint coordinates
  kRecordFailed,       // --record could not write a frame
  kEventLost,          // an event the sink refused or that did not fit its buffer
  kEvidenceRejected,   // the task DBN refused an observation (unknown label, inconsistent)
  kPerception,         // segmentation dropped points or voxels beyond capacity (counted, result still used)
  kTimeJump,           // the stream's time and the loop's cycle clock parted by more than the watchdog: the
                       // loop resynchronised its cycle clock to the stream's instead of pacing the gap
  kCount
};
static_assert(static_cast<std::size_t>(Fault::kCount) <= capacity::kMaxFaultKinds);

inline constexpr const char* kFaultNames[] = {
    "frame_missing", "frame_gap",        "stalled",          "device_lost",    "corrupt_file",
    "missing_file",  "frozen_timestamp", "time_not_increasing", "zero_depth", "depth_out_of_range",
    "skeleton_missing", "skeleton_invalid", "record_failed", "event_lost",     "evidence_rejected",
    "perception",    "time_jump"};
static_assert(sizeof kFaultNames / sizeof kFaultNames[0] == static_cast<std::size_t>(Fault::kCount));

}  // namespace taskrec::loop

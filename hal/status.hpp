#pragma once
// What a HAL call returns. A fault is a value the loop counts and reports (firmware_like/faults.hpp), never
// an exception or an abort; the backend's last_error() holds the message that names the device or file.
#include <cstdint>

namespace taskrec::hal {

enum class HalStatus : std::uint8_t {
  kOk = 0,
  kNoFrame,      // nothing arrived in time (a dropped frame, a stalled stream): the watchdog counts it
  kEndOfStream,  // a recording has no more frames
  kDeviceLost,   // the device vanished or never opened; the backend attempts to reconnect
  kCorrupt,      // a malformed or truncated file of a recording
  kMissingFile,  // a file that a recording lists is absent
  kInvalidArgument,  // a caller's buffer or setting the backend cannot use (a programmer error)
};

constexpr const char* to_string(HalStatus s) {
  switch (s) {
    case HalStatus::kOk: return "ok";
    case HalStatus::kNoFrame: return "no_frame";
    case HalStatus::kEndOfStream: return "end_of_stream";
    case HalStatus::kDeviceLost: return "device_lost";
    case HalStatus::kCorrupt: return "corrupt";
    case HalStatus::kMissingFile: return "missing_file";
    case HalStatus::kInvalidArgument: return "invalid_argument";
  }
  return "unknown";
}

}  // namespace taskrec::hal

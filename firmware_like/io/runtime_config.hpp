#pragma once
// The runtime's configuration (config/runtime.yaml documents every field with unit, range and default):
// the loop's period, watchdog and stage table, the Kinect's optics, the libfreenect device, the model and
// the default scenario. Start-up code; errors name file and line.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/common/kinect_model.hpp"
#include "hal/fake/kitchen.hpp"

namespace taskrec::io {

struct StageSetting {
  std::string name;
  std::uint32_t divider = 1;     // the stage runs every `divider` cycles
  std::uint32_t budget_us = 1000;  // a run longer than this is an overrun
  int line = 0;
};

struct RuntimeConfig {
  std::string path;
  std::int64_t frame_period_us = 33333;  // the Kinect's 30 Hz
  std::int64_t watchdog_us = 100000;     // a device silent this long is reported stalled
  std::uint32_t frame_event_every = 1;   // a `frame` event every N frames; 0: none
  std::vector<StageSetting> stages;
  hal::KinectModel kinect;
  hal::sim::KitchenLayout sim;           // the simulated Kinect's pose in the kitchen
  int device_index = 0;                  // libfreenect's device index of the Kinect
  std::uint32_t reconnect_every = 30;    // cycles between reconnection attempts of a lost device
  std::string model;                     // the task model, relative paths from the config's folder
  std::string scenario;                  // the default scenario of --hal sim

  const StageSetting* stage(const std::string& name) const {
    for (const auto& s : stages) if (s.name == name) return &s;
    return nullptr;
  }
};

bool load_runtime_config(const std::string& path, RuntimeConfig& out, std::string& error);

}  // namespace taskrec::io

#pragma once
// The runtime's configuration (config/runtime.yaml documents every field with unit, range and default):
// the loop's period, watchdog and stage table, the Kinect's optics, the libfreenect device, the model and
// the default scenario. Start-up code; errors name file and line.
#include <cstdint>
#include <string>
#include <vector>

#include "algo/objects/segmenter.hpp"
#include "hal/common/camera_pose.hpp"
#include "hal/common/kinect_model.hpp"

namespace taskrec::io {

struct StageSetting {
  std::string name;
  std::uint32_t divider = 1;     // the stage runs every `divider` cycles,
  std::uint32_t offset = 0;      // in those whose number modulo `divider` is `offset`; or, with `after`,
  std::string after;             // `offset` cycles after each cycle in which the stage `after` began a
                                 // sequence of work split over cycles (its continuation)
  std::uint32_t budget_us = 1000;  // a run longer than this is an overrun
  int line = 0;
};

// The perception stages: the model files and the settings of segmentation and tracking.
struct PerceptionSettings {
  std::string gestures;            // the gesture HMMs (config/gestures.yaml), "" = no gesture stage
  std::string objects;             // the object SVM (config/objects_svm.yaml), "" = no object recognition
  float voxel_m = 0.01f;           // segmentation voxel, m
  float plane_distance_m = 0.01f;  // table plane inlier distance, m
  float tolerance_m = 0.02f;       // cluster tolerance, m
  std::uint32_t min_cluster_points = 30;  // smaller clusters are dropped, downsampled points
  // The workspace crop in the table camera's frame (x right, y down, z forward), m: points outside are
  // not segmented.
  Vec3 workspace_min{-0.9f, -1.0f, 0.5f};
  Vec3 workspace_max{0.9f, 1.0f, 1.9f};
  std::uint32_t recognize_per_cycle = 3;  // clusters described and classified per cycle
  std::uint32_t particles = 256;   // the tracker's particles
  float grasp_radius_m = 0.12f;    // an object whose centre is this near the hand's reach is the one taken, m
  float reach_m = 0.10f;           // the hand's reach: from the hand along the forearm (the fingers), m
  float track_window_m = 0.25f;    // half size of the cube around the tracked object given to the tracker, m
  std::uint32_t track_stride = 2;  // pixel stride of the tracker's points in its window
};

// The second Kinect of the paper's set-up, watching the person (config `person_camera:`): its device and
// its pose in the kitchen frame, the same frame as the table camera's pose (`sim:`). The loop brings its
// skeleton into the table camera's frame through the two poses; the simulator renders it from this pose.
struct PersonCamera {
  bool present = false;
  int device_index = 1;
  Vec3 position{1.6f, 1.2f, 1.5f};
  float yaw_rad = 0, pitch_rad = 0;
  hal::CameraPose pose() const { return {position, yaw_rad, pitch_rad}; }
};

struct RuntimeConfig {
  std::string path;
  std::int64_t frame_period_us = 33333;  // the Kinect's 30 Hz
  std::int64_t watchdog_us = 100000;     // a device silent this long is reported stalled
  // A frame this far ahead of the clock, or a clock this far past the cycle's slot, is a time jump: one
  // fault, and the cycle clock resynchronises (shorter gaps are paced, each cycle a missing frame).
  std::int64_t time_jump_us = 10000000;
  std::uint32_t frame_event_every = 1;   // a `frame` event every N frames; 0: none
  std::vector<StageSetting> stages;
  hal::KinectModel kinect;
  // The table camera's pose in the kitchen frame (the `sim:` section: the simulator renders from it, and a
  // person camera's pose is in the same frame). The simulated kitchen's layout is the app's
  // (firmware_like/app/scenario_config.hpp, sim_layout()): the loop links no simulator.
  hal::CameraPose table_camera_pose{{0.0f, 0.0f, 1.45f}, 0.0f, 0.30f};
  int device_index = 0;                  // libfreenect's device index of the Kinect
  std::uint32_t reconnect_every = 30;    // cycles between reconnection attempts of a lost device
  // Under systemd (Type=notify): the watchdog interval the loop announces with READY=1, in microseconds;
  // 0 keeps the unit's WatchdogSec. The loop kicks the watchdog from its own cycles, four times an interval.
  std::int64_t service_watchdog_us = 0;
  std::uint32_t background_frames = 30;  // --hal kinect: frames of the empty scene the depth skeleton learns
                                         // first; 0 = no skeleton from depth
  std::string model;                     // the task model, relative paths from the config's folder
  std::string scenario;                  // the default scenario of --hal sim
  PerceptionSettings perception;
  PersonCamera person_camera;
  // The `realtime:` section (or --realtime): what the binary asks of the OS before the loop starts
  // (firmware_like/app/realtime.hpp); the loop itself knows nothing of it.
  struct Realtime {
    bool enabled = false;
    int priority = 50;                    // SCHED_FIFO priority, [1, 99]
    int cpu = -1;                         // the CPU the process is pinned to; -1: none
    std::uint32_t stack_prefault_kib = 512;  // stack touched (and so locked) before the loop starts
    bool required = false;                // a missing permission ends the run (exit 2) instead of a warning
  } realtime;

  hal::CameraPose table_camera() const { return table_camera_pose; }
  const StageSetting* stage(const std::string& name) const {
    for (const auto& s : stages) if (s.name == name) return &s;
    return nullptr;
  }
};

// The simulated table's near edge (y, kitchen frame, metres): the table camera must stand 0.3 m in front of
// it. The simulator's layout has the same value (checked where both are known, app/scenario_config.cpp).
inline constexpr float kSimTableNearEdgeY = 0.95f;

// The table segmentation of the objects stage from the perception settings: the loop's and the
// training from recordings' (the same clusters in both).
objects::SegmenterConfig segmenter_config(const PerceptionSettings& ps);

bool load_runtime_config(const std::string& path, RuntimeConfig& out, std::string& error);

}  // namespace taskrec::io

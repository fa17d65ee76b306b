#pragma once
// The HAL the loop runs on (the binary picks the backends) and what every stage is given at init: the HAL,
// the configuration, the task model and the event log.
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/loop/event_log.hpp"
#include "hal/clock.hpp"
#include "hal/event_sink.hpp"
#include "hal/ground_truth.hpp"
#include "hal/replay/recording_writer.hpp"
#include "hal/rgbd_camera.hpp"
#include "hal/service_notifier.hpp"
#include "hal/skeleton_source.hpp"

namespace taskrec::dbn {
class TaskModel;
}

namespace taskrec::loop {

// Null members disable the stages that need them.
struct HalSet {
  hal::RgbdCamera* camera = nullptr;
  hal::SkeletonSource* skeleton = nullptr;
  hal::GroundTruthSource* truth = nullptr;   // the simulator's, or a simulator recording's
  hal::Clock* clock = nullptr;
  const hal::PerfCounter* perf = nullptr;
  hal::EventSink* sink = nullptr;
  hal::RecordingWriter* recorder = nullptr;  // --record
  // The person camera (config `person_camera:`): grabbed by `grab_person`; the skeleton source is then in
  // its frame, and the skeleton stage brings the joints into the table camera's frame.
  hal::RgbdCamera* person_camera = nullptr;
  // The service manager (systemd): READY after start(), WATCHDOG from the cycles, STOPPING at the end.
  hal::ServiceNotifier* notifier = nullptr;
  // A backend without a skeleton source (`skeleton` null; a Kinect v1): the loop's depth_skeleton stage finds
  // the joints in the depth of the person camera's frame, or of the table camera's without one.
  bool skeleton_from_depth = false;
  bool has_skeleton() const { return skeleton != nullptr || skeleton_from_depth; }
};

struct StageContext {
  const io::RuntimeConfig* config = nullptr;
  const HalSet* hal = nullptr;
  const dbn::TaskModel* model = nullptr;  // null: no task DBN
  EventLog* log = nullptr;
};

}  // namespace taskrec::loop

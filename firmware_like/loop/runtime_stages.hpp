#pragma once
// The runtime's stage components (private to firmware_like/loop/runtime*.cpp).
#include <memory>

#include "firmware_like/stages/depth_skeleton_stage.hpp"
#include "firmware_like/stages/gestures_stage.hpp"
#include "firmware_like/stages/objects_stage.hpp"
#include "firmware_like/stages/sensor_stages.hpp"
#include "firmware_like/stages/task_dbn.hpp"
#include "firmware_like/stages/task_stage.hpp"
#include "firmware_like/stages/track_stage.hpp"

namespace taskrec::loop {

// The stage components and the services they share (the task DBN, the truth's labels for the oracle).
struct Stages {
  GrabStage grab;
  GrabPersonStage grab_person;
  CheckStage check;
  std::unique_ptr<DepthSkeletonStage> depth_skeleton;  // null: the HAL has a skeleton source
  SkeletonStage skeleton;
  std::unique_ptr<GesturesStage> gestures;  // null: no gesture models
  std::unique_ptr<ObjectsStage> objects;    // null: no object model
  ObjectsClustersStage objects_clusters;          // the segmentation's continuations
  ObjectsPersonStage objects_person;
  RecognizeStage recognize;
  std::unique_ptr<TrackStage> track;
  TaskStage task;
  OracleStage oracle;
  RecordStage record;
  FrameEventStage frame_event;
  TaskDbn dbn;
  TruthLabels labels;
};

}  // namespace taskrec::loop

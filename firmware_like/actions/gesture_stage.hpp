#pragma once
// The gesture stage of the runtime loop: the models of config/gestures.yaml loaded at init, one
// hal::Skeleton pushed per frame, the per-frame n-best list and the spotted gesture events out.
//
//   io::GestureConfig config;  std::string error;
//   if (!io::load_gesture_config("config/gestures.yaml", config, error)) { report error; exit 2; }
//   auto stage = std::make_unique<GestureStage>();          // large: the recogniser's caches
//   if (stage->init(config) != Status::kOk) ...              // allocates nothing after this
//   each frame:  const actions::GestureFrame& g = stage->push(skeleton);
//                g.recognition->nbest[0..count), ->p_no_gesture, ->state;  if (g.has_event) g.event
//   names:       stage->name(g.event.gesture)
//
// A joint with confidence 0 or a non-finite coordinate, or a skeleton with `tracked == false`, is missing:
// the frame has no features and counts towards the window's low confidence (never an invented gesture).
#include <array>
#include <cstddef>
#include <string>

#include "algo/actions/features.hpp"
#include "algo/actions/gesture_pipeline.hpp"
#include "algo/capacity.hpp"
#include "algo/status.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "hal/frame.hpp"

namespace taskrec::runtime {

// The five joints of a hal::Skeleton as the features' pose (same joint order).
actions::BodyPose to_body_pose(const hal::Skeleton& skeleton);

class GestureStage {
 public:
  // Copies the models and the options; the names are kept for name(). kInvalidArgument / kCapacityExceeded
  // as GesturePipeline::configure.
  Status init(const io::GestureConfig& config);
  void reset() { pipeline_.reset(); }
  const actions::GestureFrame& push(const hal::Skeleton& skeleton) {
    return pipeline_.push(skeleton.frame, to_body_pose(skeleton));
  }
  // Ends the run in progress at the end of a stream; call until false (an execution held back for the
  // overlap suppression and the run in progress may both be due).
  bool flush(actions::GestureEvent& event) { return pipeline_.flush(event); }
  // An event may still come for the frames pushed so far (GestureSpotter::busy).
  bool busy() const { return pipeline_.busy(); }
  // The model's name ("take"), "" for an index out of range.
  const char* name(int gesture) const;
  std::size_t gestures() const { return count_; }

 private:
  actions::GesturePipeline pipeline_{};
  std::array<std::array<char, capacity::kMaxNameLength>, capacity::kMaxGestures> names_{};
  std::size_t count_ = 0;
};

}  // namespace taskrec::runtime

#pragma once
// The whole per-frame gesture path of the runtime: pose -> smoothing -> invariant features ->
// (a) the sliding-window recogniser with its calibrated threshold model: the per-frame n-best list (the
// DBN's soft evidence), and (b) the spotter's Viterbi network: one event per gesture execution. firmware_like/actions/gesture_stage.hpp feeds it
// hal::Skeleton frames; tools and tests feed it BodyPose directly. Nothing allocates after configure(); the
// object is large (the recogniser's caches), create it once at init.
#include <cstddef>
#include <cstdint>

#include "algo/actions/features.hpp"
#include "algo/actions/hmm.hpp"
#include "algo/actions/recognizer.hpp"
#include "algo/actions/spotter.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

struct GesturePipelineOptions {
  std::size_t window = 45;       // frames of the sliding window, [1, kMaxWindowFrames]
  std::size_t smoothing = 1;     // frames of the joints' moving average (PoseSmoother), [1, kMaxSmoothingFrames]
  double threshold_bias = 0;     // of the window's threshold model: GestureRecognizer::set_calibration
  double temperature = 0;        // of the window's n-best and of the events' (SpotterOptions::temperature)
  SpotterOptions spotter{};      // idle gesture, min_frames, the filler's own threshold_bias
};

// One frame's output: the recognition of the window ending at this frame (n-best, p_no_gesture, state) and,
// when an execution ended, the spotted gesture.
struct GestureFrame {
  std::uint64_t frame = 0;
  FeatureStatus features = FeatureStatus::kNoPrevious;
  const Recognition* recognition = nullptr;  // points into the pipeline, valid until the next push
  // The spotting network's posterior of this frame (GestureSpotter::current), same validity.
  const Recognition* network = nullptr;
  bool has_event = false;
  GestureEvent event{};
};

class GesturePipeline {
 public:
  Status configure(const GaussianHmm* models, std::size_t count, const GesturePipelineOptions& options);
  void reset();
  const GestureFrame& push(std::uint64_t frame, const BodyPose& pose);
  // End of the stream: reports a run still in progress.
  bool flush(GestureEvent& event) { return spotter_.flush(event); }
  bool busy() const { return spotter_.busy(); }
  const GestureRecognizer& recognizer() const { return recognizer_; }

 private:
  PoseSmoother smoother_{};
  MotionFeatureStream features_{};
  GestureRecognizer recognizer_{};
  GestureSpotter spotter_{};
  GestureFrame out_{};
};

}  // namespace taskrec::actions

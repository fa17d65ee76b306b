#include "algo/actions/gesture_pipeline.hpp"

namespace taskrec::actions {

Status GesturePipeline::configure(const GaussianHmm* models, std::size_t count,
                                  const GesturePipelineOptions& options) {
  if (options.smoothing < 1 || options.smoothing > capacity::kMaxSmoothingFrames) return Status::kInvalidArgument;
  Status s = recognizer_.configure(models, count, options.window);
  if (s != Status::kOk) return s;
  s = recognizer_.set_calibration(options.threshold_bias, options.temperature);
  if (s != Status::kOk) return s;
  SpotterOptions spotting = options.spotter;
  spotting.temperature = options.temperature;
  s = spotter_.configure(models, count, spotting);
  if (s != Status::kOk) return s;
  smoother_.configure(options.smoothing);
  reset();
  return Status::kOk;
}

void GesturePipeline::reset() {
  smoother_.reset();
  features_.reset();
  recognizer_.reset();
  spotter_.reset();
  out_ = GestureFrame{};
}

const GestureFrame& GesturePipeline::push(std::uint64_t frame, const BodyPose& pose) {
  const MotionFeatures f = features_.push(smoother_.push(pose));
  out_.frame = frame;
  out_.features = f.status;
  out_.recognition = &recognizer_.push(f);
  out_.has_event = spotter_.push(frame, f, out_.event);
  out_.network = &spotter_.current();
  return out_;
}

}  // namespace taskrec::actions

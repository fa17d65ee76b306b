#include "algo/actions/spotter.hpp"

#include <algorithm>

namespace taskrec::actions {

Status GestureSpotter::configure(std::size_t gestures, std::size_t window, const SpotterOptions& options) {
  if (gestures == 0 || gestures > capacity::kMaxGestures || window == 0) return Status::kInvalidArgument;
  if (options.min_frames < 1 || options.min_frames > 1000 || options.max_gap > 30 || options.switch_frames < 1 ||
      options.switch_frames > 1000 || options.idle_gesture < -1 ||
      options.idle_gesture >= static_cast<int>(gestures)) {
    return Status::kInvalidArgument;
  }
  gestures_ = gestures;
  window_ = window;
  options_ = options;
  reset();
  return Status::kOk;
}

void GestureSpotter::reset() {
  run_ = Run{};
  other_ = Run{};
  gap_ = 0;
}

void GestureSpotter::open(Run& run, std::uint64_t frame, int label) const {
  run = Run{};
  run.active = true;
  run.label = label;
  run.start = run.last = frame;
}

bool GestureSpotter::close(Run& run, GestureEvent& event) const {
  const bool report = run.active && run.frames >= options_.min_frames;
  if (report) {
    event = GestureEvent{};
    event.count = gestures_;
    for (std::size_t g = 0; g < gestures_; ++g) {
      event.nbest[g] = {static_cast<std::uint8_t>(g), run.p_sum[g] / static_cast<double>(run.frames), 0.0};
    }
    std::sort(event.nbest.begin(), event.nbest.begin() + static_cast<std::ptrdiff_t>(gestures_),
              [](const GestureScore& a, const GestureScore& b) { return a.p > b.p; });
    event.gesture = event.nbest[0].gesture;
    event.confidence = event.nbest[0].p;
    event.start_frame = run.start;
    event.end_frame = run.last;
    event.window_start_frame = run.start + 1 >= window_ ? run.start + 1 - window_ : 0;
  }
  run = Run{};
  return report;
}

bool GestureSpotter::push(std::uint64_t frame, const Recognition& r, GestureEvent& event) {
  if (gestures_ == 0) return false;
  const bool candidate = r.state == RecognitionState::kGesture && r.best >= 0 && r.best != options_.idle_gesture;
  bool reported = false;
  if (!candidate) {
    if (run_.active && ++gap_ > options_.max_gap) {
      reported = close(run_, event);
      other_ = Run{};
      gap_ = 0;
    }
  } else if (!run_.active) {
    open(run_, frame, r.best);
    gap_ = 0;
  } else if (r.best == run_.label) {
    run_.last = frame;
    gap_ = 0;
    other_ = Run{};
  } else {
    // Another gesture leads: gather it apart until it has led for switch_frames frames in a row.
    if (!other_.active || other_.label != r.best) open(other_, frame, r.best);
    other_.last = frame;
    gap_ = 0;
    if (other_.frames + 1 >= options_.switch_frames) {
      reported = close(run_, event);
      run_ = other_;
      other_ = Run{};
    }
  }
  if (candidate) {
    Run& into = run_.active && run_.label == r.best ? run_ : other_;
    if (into.active) {
      ++into.frames;
      for (std::size_t k = 0; k < r.count; ++k) into.p_sum[r.nbest[k].gesture] += r.nbest[k].p;
    }
  }
  if (reported) event.reported_frame = frame;
  return reported;
}

bool GestureSpotter::flush(GestureEvent& event) {
  const bool reported = close(run_, event);
  other_ = Run{};
  gap_ = 0;
  return reported;
}

}  // namespace taskrec::actions

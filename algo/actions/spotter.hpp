#pragma once
// Gesture spotting on a continuous stream (issue 5): from the per-frame recognition of the sliding window,
// one event per execution of a gesture, with its start and end frame and an n-best list.
//
// The end-point rule of Lee and Kim (1999): a frame is a *candidate* while the best gesture model beats the
// (calibrated) threshold model and is not the idle gesture (rest); a run of candidate frames is one execution,
// reported when it ends, i.e. after `max_gap` + 1 frames that are no candidate. A run whose best gesture
// changes and stays changed for `switch_frames` frames is split there (two gestures without a rest between).
// Runs shorter than `min_frames` are dropped (a few frames where a fragment of motion looked like a gesture).
// The event's label is the gesture with the largest summed posterior over the run, its n-best list the
// posteriors averaged over the run. start_frame is the first candidate frame; the window that first beat
// the threshold model began up to `window` - 1 frames earlier, which `window_start_frame` reports.
// Fixed arrays; nothing allocates.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/actions/recognizer.hpp"
#include "algo/capacity.hpp"
#include "algo/status.hpp"

namespace taskrec::actions {

struct SpotterOptions {
  int idle_gesture = -1;           // model index never reported as an event (rest), -1 none
  std::size_t min_frames = 4;      // [1, 1000] frames: shorter runs are dropped
  std::size_t max_gap = 2;         // [0, 30] frames that are no candidate inside one run
  std::size_t switch_frames = 8;   // [1, 1000] frames of another best gesture that split a run
};

struct GestureEvent {
  int gesture = -1;                 // model index
  std::uint64_t start_frame = 0;    // first candidate frame of the run
  std::uint64_t end_frame = 0;      // last candidate frame of the run
  std::uint64_t window_start_frame = 0;  // first frame of the window at start_frame
  std::uint64_t reported_frame = 0; // the frame whose push() reported it
  double confidence = 0;            // nbest[0].p
  std::array<GestureScore, capacity::kMaxGestures> nbest{};  // mean posterior over the run, decreasing
  std::size_t count = 0;
};

class GestureSpotter {
 public:
  // kInvalidArgument for options out of range or gestures not in [1, kMaxGestures].
  Status configure(std::size_t gestures, std::size_t window, const SpotterOptions& options);
  void reset();
  // Feeds the recognition of `frame` (frames in increasing order). Returns true when an execution ended;
  // `event` then holds it.
  bool push(std::uint64_t frame, const Recognition& recognition, GestureEvent& event);
  // Ends a run in progress (end of the stream): true and the event when there was one long enough.
  bool flush(GestureEvent& event);

 private:
  struct Run {
    bool active = false;
    int label = -1;
    std::uint64_t start = 0, last = 0;
    std::size_t frames = 0;
    std::array<double, capacity::kMaxGestures> p_sum{};
  };
  bool close(Run& run, GestureEvent& event) const;
  void open(Run& run, std::uint64_t frame, int label) const;

  std::size_t gestures_ = 0;
  std::size_t window_ = 1;
  SpotterOptions options_{};
  Run run_{};
  // Frames of another best gesture in a row inside the run, gathered as a run of their own.
  Run other_{};
  std::size_t gap_ = 0;
};

}  // namespace taskrec::actions

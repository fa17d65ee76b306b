#include "algo/actions/spotter.hpp"

#include <algorithm>
#include <cmath>

namespace taskrec::actions {

Status GestureSpotter::configure(const GaussianHmm* models, std::size_t count, const SpotterOptions& options) {
  count_ = 0;
  if (models == nullptr || count == 0) return Status::kInvalidArgument;
  if (count > capacity::kMaxGestures) return Status::kCapacityExceeded;
  if (options.min_frames < 1 || options.min_frames > 1000 || options.release_frames > 30 || options.idle_gesture < -1 ||
      options.idle_gesture >= static_cast<int>(count) || !std::isfinite(options.threshold_bias) ||
      std::fabs(options.threshold_bias) > 50 || !std::isfinite(options.temperature) || options.temperature < 0 ||
      !(options.suppress_overlap >= 0 && options.suppress_overlap <= 1) || options.hold_frames > 120 ||
      !(options.entry_penalty >= 0 && options.entry_penalty <= 1000)) {
    return Status::kInvalidArgument;
  }
  const Status valid = validate_model_set(models, count);
  if (valid != Status::kOk) return valid;
  dims_ = models[0].dims;
  total_ = 0;
  for (std::size_t g = 0; g < count; ++g) {
    const GaussianHmm& h = models[g];
    const std::size_t N = h.states;
    // The last state of a trained model keeps itself forever (it ends the segmented instance); in a stream
    // it must be left, at the model's mean rate of leaving a state.
    double stay = 0.5;
    if (N > 1) {
      stay = 0;
      for (std::size_t i = 0; i + 1 < N; ++i) stay += h.a(i, i);
      stay /= static_cast<double>(N - 1);
      stay = std::clamp(stay, 0.05, 0.95);
    }
    offset_[g] = total_;
    states_[g] = N;
    final_stay_[g] = std::log(stay);
    final_exit_[g] = std::log(1 - stay);
    for (std::size_t j = 0; j < N; ++j) {
      const std::size_t k = total_ + j;
      owner_[k] = static_cast<std::uint8_t>(g);
      const bool last = j + 1 == N;
      const double a = last ? stay : h.a(j, j);
      log_stay_[k] = a > 0 ? std::log(a) : -INFINITY;
      log_next_[k] = !last && h.a(j, j + 1) > 0 ? std::log(h.a(j, j + 1)) : -INFINITY;
      filler_stay_[k] = log_stay_[k];
      filler_exit_[k] = a < 1 ? std::log(1 - a) : -INFINITY;
    }
    total_ += N;
  }
  if (const Status s = emissions_.configure(models, count); s != Status::kOk) return s;
  count_ = count;
  options_ = options;
  reset();
  return Status::kOk;
}

void GestureSpotter::reset() {
  gesture_.fill(-INFINITY);
  filler_.fill(-INFINITY);
  start_.fill(0);
  hub_ = 0;
  started_ = false;
  active_ = false;
  label_ = -1;
  away_ = 0;
  held_ = false;
  current_ = Recognition{};
}

bool GestureSpotter::overlapping(std::uint64_t a0, std::uint64_t a1, std::uint64_t b0, std::uint64_t b1) const {
  if (options_.suppress_overlap >= 1) return false;
  const std::uint64_t lo = std::max(a0, b0), hi = std::min(a1, b1);
  if (hi < lo) return false;
  const double shared = static_cast<double>(hi - lo + 1);
  const double shorter = static_cast<double>(std::min(a1 - a0, b1 - b0) + 1);
  return shared > options_.suppress_overlap * shorter;
}

bool GestureSpotter::offer(const GestureEvent& closed, std::uint64_t frame, GestureEvent& event) {
  if (held_ && overlapping(held_event_.start_frame, held_event_.end_frame, closed.start_frame, closed.end_frame)) {
    if (closed.confidence > held_event_.confidence) held_event_ = closed;
    held_since_ = frame;
    return false;
  }
  const bool released = held_;
  if (released) event = held_event_;
  held_ = true;
  held_event_ = closed;
  held_since_ = frame;
  return released;
}

void GestureSpotter::fill_event(GestureEvent& e) const {
  e = GestureEvent{};
  e.count = count_;
  e.start_frame = run_start_;
  e.end_frame = run_end_;
  const double frames = static_cast<double>(run_end_ - run_start_ + 1);
  const double beta = options_.temperature > 0 ? 1.0 / (options_.temperature * frames) : 1.0;
  double m = end_filler_;
  for (std::size_t g = 0; g < count_; ++g) m = std::max(m, end_scores_[g]);
  double z = std::exp(beta * (end_filler_ - m));
  const double filler = z;
  for (std::size_t g = 0; g < count_; ++g) {
    const double p = std::exp(beta * (end_scores_[g] - m));
    e.nbest[g] = {static_cast<std::uint8_t>(g), p, end_scores_[g]};
    z += p;
  }
  for (std::size_t g = 0; g < count_; ++g) e.nbest[g].p /= z;
  e.p_no_gesture = filler / z;
  std::sort(e.nbest.begin(), e.nbest.begin() + static_cast<std::ptrdiff_t>(count_),
            [](const GestureScore& a, const GestureScore& b) { return a.p > b.p; });
  e.gesture = label_;
  for (std::size_t g = 0; g < count_; ++g) {
    if (e.nbest[g].gesture == label_) e.confidence = e.nbest[g].p;
  }
}

bool GestureSpotter::close(GestureEvent& event) {
  const bool report = active_ && label_ != options_.idle_gesture &&
                      run_end_ - run_start_ + 1 >= options_.min_frames;
  if (report) fill_event(event);  // into closed_: offer() decides
  active_ = false;
  away_ = 0;
  return report;
}

bool GestureSpotter::push(std::uint64_t frame, const MotionFeatures& features, GestureEvent& event) {
  if (count_ == 0) return false;
  const bool missing = !features.ok();
  std::array<double, kStates> lb{};  // 0 for a missing frame: marginalised
  if (!missing) emissions_.log_emissions(features.value.data(), lb.data());
  const double hub = started_ ? hub_ : 0.0;
  started_ = true;
  const double entry = -std::log(static_cast<double>(count_ + 1));  // into a gesture or into the filler
  const double filler_entry = entry - std::log(static_cast<double>(total_));
  const double gesture_entry = entry - options_.entry_penalty;  // the filler pays it too, the idle gesture not
  const double between = total_ > 1 ? -std::log(static_cast<double>(total_ - 1)) : -INFINITY;
  // The filler: the best and second-best score of leaving a state, so that "from any other state" is O(1).
  double best = -INFINITY, second = -INFINITY;
  std::size_t best_k = 0;
  for (std::size_t k = 0; k < total_; ++k) {
    const double l = filler_[k] + filler_exit_[k];
    if (l > best) {
      second = best;
      best = l;
      best_k = k;
    } else if (l > second) {
      second = l;
    }
  }
  double filler_max = -INFINITY;
  double leave_sum = 0;
  for (std::size_t k = 0; k < total_; ++k) {
    const double other = (k == best_k ? second : best) + between;
    const double from = std::max({filler_[k] + filler_stay_[k], other, hub + filler_entry - options_.entry_penalty});
    filler_[k] = from + lb[k] + options_.threshold_bias;
    filler_max = std::max(filler_max, filler_[k]);
    leave_sum += filler_exit_[k] > -INFINITY ? std::exp(filler_exit_[k]) : 0.0;
  }
  const double filler_exit = std::log(std::max(leave_sum / static_cast<double>(total_), 1e-6));
  // The gestures, last state first so that each state still sees its left neighbour's previous score.
  double new_hub = filler_max + filler_exit;
  for (std::size_t g = 0; g < count_; ++g) {
    const std::size_t off = offset_[g], N = states_[g];
    const double into = static_cast<int>(g) == options_.idle_gesture ? entry : gesture_entry;  // rest: free
    for (std::size_t j = N; j-- > 0;) {
      const std::size_t k = off + j;
      double from = gesture_[k] + log_stay_[k];
      std::uint64_t start = start_[k];
      if (j > 0) {
        const double step = gesture_[k - 1] + log_next_[k - 1];
        if (step > from) {
          from = step;
          start = start_[k - 1];
        }
      } else if (hub + into > from) {
        from = hub + into;
        start = frame;
      }
      gesture_[k] = from + lb[k];
      start_[k] = start;
    }
    new_hub = std::max(new_hub, gesture_[off + N - 1] + final_exit_[g]);
  }
  // Renormalise: the best state of the network scores 0.
  double m = filler_max;
  std::size_t best_state = kStates;  // kStates: the filler
  for (std::size_t k = 0; k < total_; ++k) {
    if (gesture_[k] > m) {
      m = gesture_[k];
      best_state = k;
    }
  }
  for (std::size_t k = 0; k < total_; ++k) {
    gesture_[k] -= m;
    filler_[k] -= m;
  }
  hub_ = new_hub - m;
  // The frame's posterior over the gestures and the filler.
  {
    Recognition& c = current_;
    c = Recognition{};
    const std::uint64_t lead = best_state < kStates ? frame - start_[best_state] + 1 : options_.min_frames;
    const double frames = static_cast<double>(std::max<std::uint64_t>(lead, options_.min_frames));
    const double beta = options_.temperature > 0 ? 1.0 / (options_.temperature * frames) : 1.0;
    double z = std::exp(beta * (filler_max - m));
    const double filler = z;
    for (std::size_t h = 0; h < count_; ++h) {
      double b = -INFINITY;
      for (std::size_t j = 0; j < states_[h]; ++j) b = std::max(b, gesture_[offset_[h] + j]);
      const double p = std::exp(beta * b);
      c.nbest[h] = {static_cast<std::uint8_t>(h), p, b};
      z += p;
    }
    for (std::size_t h = 0; h < count_; ++h) c.nbest[h].p /= z;
    c.p_no_gesture = filler / z;
    c.log_likelihood_no_gesture = filler_max - m;
    c.count = count_;
    std::sort(c.nbest.begin(), c.nbest.begin() + static_cast<std::ptrdiff_t>(count_),
              [](const GestureScore& a, const GestureScore& b) { return a.p > b.p; });
    c.missing_frames = missing ? 1 : 0;
    if (best_state < kStates) {
      c.state = RecognitionState::kGesture;
      c.best = owner_[best_state];
      c.confidence = c.nbest[0].p;
    } else {
      c.state = RecognitionState::kRejected;
    }
  }
  // The end-point rule.
  bool candidate = false;
  int g = -1;
  if (best_state < kStates) {
    g = owner_[best_state];
    candidate = best_state == offset_[static_cast<std::size_t>(g)] + states_[static_cast<std::size_t>(g)] - 1;
  }
  bool closed = false;
  const bool same_path = active_ && g == label_ && start_[best_state] == run_start_;
  if (candidate && !same_path) {
    if (active_) closed = close(closed_);
    active_ = true;
    label_ = g;
    run_start_ = start_[best_state];
  }
  if (candidate) {
    away_ = 0;
    run_end_ = frame;
    for (std::size_t h = 0; h < count_; ++h) end_scores_[h] = gesture_[offset_[h] + states_[h] - 1];
    end_filler_ = filler_max - m;
  } else if (same_path) {
    // The lead went back to an earlier state of the same path (one stroke of a cut): the run stays open.
    away_ = 0;
  } else if (active_ && ++away_ > options_.release_frames) {
    // Another path (another gesture, another start, the filler) has led for release_frames + 1 frames.
    closed = close(closed_);
  }
  bool reported = closed && offer(closed_, frame, event);
  if (!reported && held_ && frame >= held_since_ + options_.hold_frames &&
      !(active_ && overlapping(held_event_.start_frame, held_event_.end_frame, run_start_,
                               std::max(run_end_, held_event_.end_frame)))) {
    // Nothing in progress overlaps the held execution and hold_frames have passed: it is final.
    event = held_event_;
    held_ = false;
    reported = true;
  }
  if (reported) event.reported_frame = frame;
  return reported;
}

bool GestureSpotter::flush(GestureEvent& event) {
  if (active_ && close(closed_)) {
    if (offer(closed_, held_since_, event)) return true;
  }
  if (!held_) return false;
  event = held_event_;
  held_ = false;
  return true;
}

}  // namespace taskrec::actions

// The `hmm` suite: the paper's eight gesture HMMs (8 states of 4 Gaussians each, the 16 motion features) and their threshold
// model advancing the sliding window by one frame (GestureRecognizer::push: the frame's emissions, then the
// forward pass of every model over the window); and the spotting network over the same models advancing one
// frame (GestureSpotter::push), which the runtime runs beside it (algo/actions/gesture_pipeline.hpp).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

#include "algo/actions/recognizer.hpp"
#include "algo/actions/spotter.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "tools/bench/bench.hpp"

namespace taskrec::bench {

int run_hmm(const Options& o) {
  constexpr std::size_t kGestures = 8;  // rest, take, release, cut, pour, point, stop, start
  constexpr std::size_t kStates = 8;    // as trained on MSRC-12 (docs/actions.md)
  constexpr std::size_t kWindow = 60;   // 2 s at 30 Hz, the MSRC-12 instance length
  constexpr std::size_t kMixtures = 4;  // Gaussians per state, as config/gestures.yaml has them
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 1);
  std::vector<actions::GaussianHmm> models;
  for (std::size_t g = 0; g < kGestures; ++g) {
    actions::GaussianHmm h = actions::make_left_to_right(kStates, actions::kMotionFeatures, 7.5);
    h.mixtures = kMixtures;
    for (std::size_t s = 0; s < kStates; ++s) {
      for (std::size_t m = 0; m < kMixtures; ++m) {
        h.w(s, m) = 1.0 / kMixtures;
        for (std::size_t d = 0; d < actions::kMotionFeatures; ++d) {
          h.mu(s, d, m) = n(rng);
          h.var(s, d, m) = 0.05 + std::fabs(n(rng));
        }
      }
    }
    models.push_back(h);
  }
  auto recognizer = std::make_unique<actions::GestureRecognizer>();
  if (recognizer->configure(models.data(), models.size(), kWindow) != Status::kOk) {
    std::cerr << "taskrec-bench hmm: the models were refused\n";
    return 1;
  }
  // Frames drawn from the models' states in turn, so that the forward passes see realistic likelihoods.
  std::vector<actions::MotionFeatures> frames(256);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const actions::GaussianHmm& h = models[(k / 60) % kGestures];
    const std::size_t s = (k % 60) / 8 < kStates ? (k % 60) / 8 : kStates - 1;
    frames[k].status = actions::FeatureStatus::kOk;
    for (std::size_t d = 0; d < actions::kMotionFeatures; ++d) {
      frames[k].value[d] = h.mu(s, d) + std::sqrt(h.var(s, d)) * n(rng);
    }
  }
  for (std::size_t k = 0; k < kWindow; ++k) recognizer->push(frames[k]);  // fill the window
  using clock = std::chrono::steady_clock;
  // Calls step(k) in doubling batches for o.seconds; returns microseconds and allocations per call.
  auto measure = [&](auto&& step, std::size_t& steps, double& allocations) {
    std::size_t batch = 1;
    steps = 0;
    const std::size_t before = allocation_count();
    const auto start = clock::now();
    auto now = start;
    while (std::chrono::duration<double>(now - start).count() < o.seconds) {
      for (std::size_t k = 0; k < batch; ++k) step(steps + k);
      steps += batch;
      batch = std::min<std::size_t>(batch * 2, 1024);
      now = clock::now();
    }
    allocations = static_cast<double>(allocation_count() - before) / static_cast<double>(steps);
    return std::chrono::duration<double, std::micro>(now - start).count() / static_cast<double>(steps);
  };
  std::size_t steps = 0, gestures = 0;
  double allocations = 0;
  const double us = measure([&](std::size_t k) {
    const actions::Recognition& r = recognizer->push(frames[k % frames.size()]);
    gestures += r.state == actions::RecognitionState::kGesture ? 1 : 0;
  }, steps, allocations);
  auto spotter = std::make_unique<actions::GestureSpotter>();
  actions::SpotterOptions so;
  so.idle_gesture = 0;
  if (spotter->configure(models.data(), models.size(), so) != Status::kOk) {
    std::cerr << "taskrec-bench hmm: the spotter refused the models\n";
    return 1;
  }
  std::size_t spot_steps = 0, events = 0;
  double spot_allocations = 0;
  actions::GestureEvent event;
  const double spot_us = measure([&](std::size_t k) {
    events += spotter->push(k, frames[k % frames.size()], event) ? 1 : 0;
  }, spot_steps, spot_allocations);
  allocations = std::max(allocations, spot_allocations);
  if (o.json) {
    std::printf("{\"suite\":\"hmm\",\"gestures\":%zu,\"states\":%zu,\"mixtures\":%zu,\"window\":%zu,\"frames\":%zu,"
                "\"us_per_frame\":%.3f,\"allocations_per_frame\":%.3f,\"spotter_us_per_frame\":%.3f}\n",
                kGestures, kStates, kMixtures, kWindow, steps, us, allocations, spot_us);
  } else {
    std::printf("hmm: %zu gestures x %zu states x %zu Gaussians, window %zu frames: %.3f us per frame, %.3f "
                "allocations per frame (%zu frames, %zu with a gesture); spotter %.3f us per frame (%zu frames, %zu "
                "events)\n",
                kGestures, kStates, kMixtures, kWindow, us, allocations, steps, gestures, spot_us, spot_steps, events);
  }
  return 0;
}

}  // namespace taskrec::bench

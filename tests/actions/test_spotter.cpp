// The spotting network and the pose smoother on synthetic models and poses: where the gestures were put in
// the stream is the truth.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tests/actions/synthetic_gestures.hpp"
#include "algo/actions/spotter.hpp"

using namespace taskrec::actions;
using taskrec::Status;

namespace {


// Gesture g (states raise features 3g + s, 3g + s + 1); g = 100: the idle model, every feature 0.
GaussianHmm gesture(std::size_t g) { return taskrec::testing::synthetic_gesture(g < 100 ? g : 0, 3, g >= 100); }

MotionFeatures frame_of(const GaussianHmm& h, std::size_t s, std::mt19937& rng) {
  return taskrec::testing::sample_frame(h, s, rng);
}

struct Truth {
  int gesture;
  std::uint64_t start, end;
};

}  // namespace

TEST_CASE("the spotter reports each gesture of a stream once, with its label, start and end") {
  // Models 0..2 are gestures, model 3 is idle; the stream: idle, g, idle, g, ... in a seeded order.
  std::vector<GaussianHmm> models = {gesture(0), gesture(1), gesture(2), gesture(100)};
  auto spotter = std::make_unique<GestureSpotter>();
  SpotterOptions o;
  o.idle_gesture = 3;
  o.min_frames = 8;
  REQUIRE(spotter->configure(models.data(), models.size(), o) == Status::kOk);
  std::mt19937 rng(11);
  std::vector<Truth> truth;
  std::vector<GestureEvent> events;
  std::uint64_t t = 0;
  GestureEvent e;
  auto push = [&](const MotionFeatures& f) {
    if (spotter->push(t, f, e)) events.push_back(e);
    ++t;
  };
  const int order[] = {0, 2, 1, 1, 0, 2, 2, 0, 1};
  for (int g : order) {
    const std::size_t idle = 10 + rng() % 20;
    for (std::size_t k = 0; k < idle; ++k) push(frame_of(models[3], k * 4 / idle, rng));
    const std::size_t frames = 24 + rng() % 16;  // 6-10 frames a state
    truth.push_back({g, t, t + frames - 1});
    for (std::size_t k = 0; k < frames; ++k) push(frame_of(models[static_cast<std::size_t>(g)], k * 4 / frames, rng));
    // At the gesture's last frame the network's own posterior names it.
    CHECK(spotter->current().state == RecognitionState::kGesture);
    CHECK(spotter->current().best == g);
    CHECK(spotter->current().nbest[0].gesture == g);
  }
  for (int k = 0; k < 20; ++k) push(frame_of(models[3], 3, rng));
  while (spotter->flush(e)) events.push_back(e);

  std::string seen;
  for (const auto& ev : events) {
    seen += std::to_string(ev.gesture) + " " + std::to_string(ev.start_frame) + "-" + std::to_string(ev.end_frame) + "; ";
  }
  INFO("events: " << seen);
  REQUIRE(events.size() == truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    CAPTURE(k);
    CHECK(events[k].gesture == truth[k].gesture);
    CHECK(std::llabs(static_cast<long long>(events[k].start_frame) - static_cast<long long>(truth[k].start)) <= 3);
    CHECK(std::llabs(static_cast<long long>(events[k].end_frame) - static_cast<long long>(truth[k].end)) <= 3);
    CHECK(events[k].reported_frame > events[k].end_frame);
    REQUIRE(events[k].count == models.size());
    CHECK(events[k].nbest[0].gesture == truth[k].gesture);
    double sum = events[k].p_no_gesture;
    for (std::size_t j = 0; j < events[k].count; ++j) sum += events[k].nbest[j].p;
    CHECK(sum == doctest::Approx(1.0));
  }
}

TEST_CASE("the overlap suppression keeps gestures that follow each other and holds events back") {
  // Gestures back to back with no idle between: their executions touch but do not overlap, so the
  // suppression must keep every one; an event comes hold_frames after its execution ended at the earliest,
  // or when the next, non-overlapping execution has closed.
  std::vector<GaussianHmm> models = {gesture(0), gesture(1), gesture(2), gesture(100)};
  for (std::size_t hold : {std::size_t{0}, std::size_t{8}, std::size_t{30}}) {
    CAPTURE(hold);
    SpotterOptions o;
    o.idle_gesture = 3;
    o.hold_frames = hold;
    auto spotter = std::make_unique<GestureSpotter>();
    REQUIRE(spotter->configure(models.data(), models.size(), o) == Status::kOk);
    std::mt19937 rng(5);
    std::vector<Truth> truth;
    std::vector<GestureEvent> events;
    GestureEvent e;
    std::uint64_t t = 0;
    auto push = [&](const MotionFeatures& f) { t += spotter->push(t, f, e) ? (events.push_back(e), 1) : 1; };
    for (int k = 0; k < 10; ++k) push(frame_of(models[3], 0, rng));
    for (int g : {0, 1, 2, 0, 2, 1}) {
      const std::size_t frames = 24 + rng() % 16;
      truth.push_back({g, t, t + frames - 1});
      for (std::size_t k = 0; k < frames; ++k) push(frame_of(models[static_cast<std::size_t>(g)], k * 4 / frames, rng));
    }
    for (int k = 0; k < 5; ++k) push(frame_of(models[3], 3, rng));
    while (spotter->flush(e)) events.push_back(e);  // the held event and the run in progress
    REQUIRE(events.size() == truth.size());
    for (std::size_t k = 0; k < truth.size(); ++k) {
      CAPTURE(k);
      CHECK(events[k].gesture == truth[k].gesture);
      // Back to back, the boundary is blurred by up to a state (6-10 frames here).
      CHECK(std::llabs(static_cast<long long>(events[k].start_frame) - static_cast<long long>(truth[k].start)) <= 8);
      // Held back for hold_frames, unless the next execution, which does not overlap it, closes first.
      if (k + 1 < truth.size()) {
        CHECK(events[k].reported_frame >= std::min(events[k].end_frame + hold, events[k + 1].end_frame));
      }
    }
  }
}

TEST_CASE("the spotter reports nothing on idle motion and on missing frames") {
  std::vector<GaussianHmm> models = {gesture(0), gesture(1), gesture(100)};
  auto spotter = std::make_unique<GestureSpotter>();
  SpotterOptions o;
  o.idle_gesture = 2;
  REQUIRE(spotter->configure(models.data(), models.size(), o) == Status::kOk);
  std::mt19937 rng(3);
  GestureEvent e;
  std::size_t reported = 0;
  MotionFeatures none;  // status kNoPrevious: no evidence
  for (std::uint64_t t = 0; t < 400; ++t) {
    reported += spotter->push(t, t % 100 < 60 ? frame_of(models[2], 1, rng) : none, e) ? 1 : 0;
  }
  while (spotter->flush(e)) ++reported;
  CHECK(reported == 0);
}

TEST_CASE("a temperature softens the n-best of the events and a filler bias below zero lets more gestures pass") {
  std::vector<GaussianHmm> models = {gesture(0), gesture(1), gesture(100)};
  auto run = [&](double bias, double temperature) {
    auto spotter = std::make_unique<GestureSpotter>();
    SpotterOptions o;
    o.idle_gesture = 2;
    o.threshold_bias = bias;
    o.temperature = temperature;
    REQUIRE(spotter->configure(models.data(), models.size(), o) == Status::kOk);
    std::mt19937 rng(8);
    std::vector<GestureEvent> events;
    GestureEvent e;
    std::uint64_t t = 0;
    for (int rep = 0; rep < 4; ++rep) {
      for (int k = 0; k < 20; ++k) {
        if (spotter->push(t++, frame_of(models[2], 0, rng), e)) events.push_back(e);
      }
      for (std::size_t k = 0; k < 32; ++k) {
        if (spotter->push(t++, frame_of(models[0], k / 8, rng), e)) events.push_back(e);
      }
    }
    if (spotter->flush(e)) events.push_back(e);
    return events;
  };
  const auto exact = run(0, 0);
  const auto soft = run(0, 1.0);
  REQUIRE(!exact.empty());
  REQUIRE(!soft.empty());
  CHECK(exact[0].gesture == 0);
  CHECK(soft[0].gesture == 0);
  CHECK(soft[0].confidence < exact[0].confidence);
  CHECK(soft[0].confidence > 0.3);
  CHECK(run(-5, 0).size() >= run(5, 0).size());
}

TEST_CASE("the entry penalty keeps the slow end of one execution from being reported as a second gesture") {
  // A: three states at 1, 2, 3 on feature 0; B: one state at 3.3; rest (idle): 0. The stream performs A and
  // then lingers 12 frames at 3.3, which B explains by 0.9 nats a frame better than A's last state: without a
  // penalty the network's path goes from A into B, and the two runs overlap (A's last state led until B's
  // path, entered at the lingering's start, took over), so the more confident B is the one event and A's
  // execution is lost; with 40 nats for entering B it reports A alone, ending at the lingering's end.
  auto model = [](std::vector<double> means) {
    GaussianHmm h = make_left_to_right(means.size(), kMotionFeatures, 8.0);
    for (std::size_t s = 0; s < means.size(); ++s) {
      for (std::size_t d = 0; d < kMotionFeatures; ++d) {
        h.mu(s, d) = d == 0 ? means[s] : 0.0;
        h.var(s, d) = 0.05;
      }
    }
    return h;
  };
  std::vector<GaussianHmm> models = {model({1, 2, 3}), model({3.3}), model({0})};
  auto run = [&](double penalty) {
    auto spotter = std::make_unique<GestureSpotter>();
    SpotterOptions o;
    o.idle_gesture = 2;
    o.entry_penalty = penalty;
    REQUIRE(spotter->configure(models.data(), models.size(), o) == Status::kOk);
    std::vector<double> x(20, 0.0);
    for (double v : {1.0, 2.0, 3.0}) x.insert(x.end(), 8, v);
    x.insert(x.end(), 12, 3.3);
    x.insert(x.end(), 20, 0.0);
    std::vector<GestureEvent> events;
    GestureEvent e;
    for (std::size_t t = 0; t < x.size(); ++t) {
      MotionFeatures f;
      f.status = FeatureStatus::kOk;
      f.value[0] = x[t];
      if (spotter->push(t, f, e)) events.push_back(e);
    }
    while (spotter->flush(e)) events.push_back(e);
    return events;
  };
  const auto plain = run(0);
  REQUIRE(plain.size() == 1);
  CHECK(plain[0].gesture == 1);
  CHECK(plain[0].start_frame == 44);
  const auto penalised = run(40);
  REQUIRE(penalised.size() == 1);
  CHECK(penalised[0].gesture == 0);
  CHECK(penalised[0].start_frame <= 22);
  CHECK(penalised[0].end_frame >= 53);  // the lingering ends at frame 55
}

TEST_CASE("the spotter refuses bad options and inconsistent models") {
  std::vector<GaussianHmm> models = {gesture(0), gesture(1)};
  auto spotter = std::make_unique<GestureSpotter>();
  SpotterOptions o;
  o.idle_gesture = 2;  // no such model
  CHECK(spotter->configure(models.data(), models.size(), o) == Status::kInvalidArgument);
  o.idle_gesture = -1;
  o.threshold_bias = NAN;
  CHECK(spotter->configure(models.data(), models.size(), o) == Status::kInvalidArgument);
  o.threshold_bias = 0;
  o.entry_penalty = -1;
  CHECK(spotter->configure(models.data(), models.size(), o) == Status::kInvalidArgument);
  o.entry_penalty = 0;
  models[1].dims = 3;
  CHECK(spotter->configure(models.data(), models.size(), o) == Status::kInvalidArgument);
}

TEST_CASE("the pose smoother averages each joint over its last samples and keeps a missing joint missing") {
  PoseSmoother s;
  s.configure(4);
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 0.02);
  double raw = 0, smooth = 0;
  for (int t = 0; t < 400; ++t) {
    BodyPose p;
    p.tracked.fill(true);
    for (std::size_t j = 0; j < kBodyJoints; ++j) p.joint[j] = {1.0 + n(rng), 2.0, 3.0};
    const BodyPose o = s.push(p);
    if (t >= 4) {
      raw += std::pow(p.joint[0].x - 1.0, 2);
      smooth += std::pow(o.joint[0].x - 1.0, 2);
    }
  }
  // Four independent samples: the variance falls to a quarter (within sampling error).
  CHECK(smooth / raw == doctest::Approx(0.25).epsilon(0.2));
  BodyPose gap;
  gap.tracked.fill(true);
  gap.tracked[2] = false;
  for (std::size_t j = 0; j < kBodyJoints; ++j) gap.joint[j] = {5.0, 5.0, 5.0};
  const BodyPose o = s.push(gap);
  CHECK_FALSE(o.tracked[2]);
  // After the gap joint 2 starts again from its first new sample, not from the old ones.
  BodyPose back = gap;
  back.tracked[2] = true;
  CHECK(s.push(back).joint[2].x == doctest::Approx(5.0));
  // Its tracked neighbours keep averaging over the old samples too.
  CHECK(o.joint[0].x < 5.0);
}

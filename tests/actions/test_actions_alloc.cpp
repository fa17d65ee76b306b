// Nothing allocates per frame: the feature stream and the recogniser after configure(), counted by the
// replaced global operator new (firmware_like/alloc_counter.cpp).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "algo/actions/gesture_pipeline.hpp"
#include "algo/actions/recognizer.hpp"
#include "firmware_like/alloc_counter.hpp"

using namespace taskrec::actions;

TEST_CASE("the feature stream and the recogniser do not allocate per frame") {
  std::vector<GaussianHmm> models(8, make_left_to_right(8, kMotionFeatures, 6.0));
  auto r = std::make_unique<GestureRecognizer>();
  REQUIRE(r->configure(models.data(), models.size(), 60) == taskrec::Status::kOk);
  MotionFeatureStream stream;
  const std::size_t before = taskrec::allocation_count();
  std::size_t recognised = 0;
  for (int k = 0; k < 200; ++k) {
    BodyPose p;
    for (std::size_t j = 0; j < kBodyJoints; ++j) {
      p.joint[j] = {0.1 * static_cast<double>(j) + 0.01 * std::sin(0.1 * k), 0.2 * static_cast<double>(j), 2.0};
    }
    p.tracked.fill(k % 50 != 7);  // a vanished skeleton now and then
    const Recognition& out = r->push(stream.push(p));
    recognised += out.state != RecognitionState::kFilling ? 1 : 0;
  }
  CHECK(taskrec::allocation_count() == before);
  CHECK(recognised > 100);
}

TEST_CASE("the gesture pipeline (smoothing, features, recogniser, spotter) does not allocate per frame") {
  std::vector<GaussianHmm> models(8, make_left_to_right(8, kMotionFeatures, 6.0));
  auto pipeline = std::make_unique<GesturePipeline>();
  GesturePipelineOptions o;
  o.window = 45;
  o.smoothing = 5;
  o.spotter.idle_gesture = 0;
  REQUIRE(pipeline->configure(models.data(), models.size(), o) == taskrec::Status::kOk);
  const std::size_t before = taskrec::allocation_count();
  std::size_t recognised = 0;
  for (int k = 0; k < 300; ++k) {
    BodyPose p;
    for (std::size_t j = 0; j < kBodyJoints; ++j) {
      p.joint[j] = {0.1 * static_cast<double>(j) + 0.05 * std::sin(0.2 * k), 0.2 * static_cast<double>(j), 2.0};
    }
    p.tracked.fill(k % 60 != 7);
    const GestureFrame& f = pipeline->push(static_cast<std::uint64_t>(k), p);
    recognised += f.recognition->state != RecognitionState::kFilling ? 1 : 0;
  }
  GestureEvent e;
  pipeline->flush(e);
  CHECK(taskrec::allocation_count() == before);
  CHECK(recognised > 200);
}

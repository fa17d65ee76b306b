// The object tracker: its allocation-free contract, and on the simulated Prepare Tea I scenario
// (config/scenarios/prepare_tea_1.yaml) the tracked centre against the simulator's true object centre through
// every take, pour and release.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "algo/objects/depth_to_points.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "algo/objects/tracker.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "tools/perception/sim_views.hpp"

using namespace taskrec;

TEST_CASE("tracker: a template moved by a known step is found there, with and without the hand's motion") {
  auto tracker = std::make_unique<objects::Tracker>();
  // A 6 x 6 x 10 cm box's surface every 5 mm around (0.1, 0.2, 1.2).
  std::vector<float> box;
  for (double x = -0.03; x <= 0.03 + 1e-9; x += 0.005)
    for (double y = -0.03; y <= 0.03 + 1e-9; y += 0.005)
      for (double z = -0.05; z <= 0.05 + 1e-9; z += 0.005)
        if (std::fabs(x) > 0.029 || std::fabs(y) > 0.029 || std::fabs(z) > 0.049) {
          box.push_back(static_cast<float>(0.1 + x));
          box.push_back(static_cast<float>(0.2 + y));
          box.push_back(static_cast<float>(1.2 + z));
        }
  const Vec3 centre{0.1f, 0.2f, 1.2f};
  REQUIRE(tracker->init(centre, box.data(), box.size() / 3, nullptr) == Status::kOk);
  CHECK(tracker->template_size() <= capacity::kMaxTemplatePoints);
  // Move 1.5 cm per frame along x for 10 frames: a constant velocity the filter has to pick up.
  objects::TrackEstimate est;
  std::vector<float> moved(box.size());
  for (int f = 1; f <= 10; ++f) {
    for (std::size_t i = 0; i < box.size(); i += 3) {
      moved[i] = box[i] + 0.015f * static_cast<float>(f);
      moved[i + 1] = box[i + 1];
      moved[i + 2] = box[i + 2];
    }
    REQUIRE(tracker->step(moved.data(), moved.size() / 3, nullptr, est) == Status::kOk);
    CHECK_FALSE(est.lost);
    CHECK(std::fabs(est.position[0] - (0.1f + 0.015f * static_cast<float>(f))) < 0.01f);
    CHECK(std::fabs(est.position[1] - 0.2f) < 0.01f);
    CHECK(std::fabs(est.position[2] - 1.2f) < 0.01f);
  }
  // A jump of 8 cm that the hand made too: the hand's displacement carries the particles.
  REQUIRE(tracker->init(centre, box.data(), box.size() / 3, &centre) == Status::kOk);
  for (std::size_t i = 0; i < box.size(); i += 3) moved[i] = box[i], moved[i + 1] = box[i + 1] - 0.08f, moved[i + 2] = box[i + 2];
  const Vec3 hand{0.1f, 0.12f, 1.2f};
  REQUIRE(tracker->step(moved.data(), moved.size() / 3, &hand, est) == Status::kOk);
  CHECK(std::fabs(est.position[1] - 0.12f) < 0.01f);
  // Nothing in view: lost, and the estimate stays near the prediction.
  REQUIRE(tracker->step(moved.data(), 0, &hand, est) == Status::kOk);
  CHECK(est.lost);
}

TEST_CASE("tracker: the object in hand stays within 3 cm of its true centre through Prepare Tea I") {
  const std::string root = TASKREC_SOURCE_DIR;
  // The Kinect model and the kitchen of the defaults (those of config/runtime.yaml and of the training
  // views), 30 Hz.
  struct {
    hal::KinectModel kinect;
    hal::sim::KitchenLayout sim;
    std::int64_t frame_period_us = 33333;
  } config;
  hal::sim::Scenario scenario;
  objects::ObjectModel model;
  std::string error;
  REQUIRE_MESSAGE(io::load_scenario(root + "/config/scenarios/prepare_tea_1.yaml", scenario, error), error);
  REQUIRE_MESSAGE(io::load_objects_model(root + "/config/objects_svm.yaml", model, error), error);
  hal::VirtualClock clock;
  hal::SimKitchen sim(scenario, config.kinect, clock, config.frame_period_us, config.sim);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::FrameBuffers buffers;
  buffers.allocate();
  hal::RgbdFrame frame = buffers.view();
  std::vector<float> xyz(3 * hal::kPixels);
  auto seg = std::make_unique<objects::Segmenter>(tools::table_segmenter_config());
  auto rec = std::make_unique<objects::ObjectRecognizer>();
  REQUIRE(rec->configure(model) == Status::kOk);
  auto tracker = std::make_unique<objects::Tracker>();
  const objects::Intrinsics in{static_cast<float>(config.kinect.rgb.fx), static_cast<float>(config.kinect.rgb.fy),
                               static_cast<float>(config.kinect.rgb.cx), static_cast<float>(config.kinect.rgb.cy)};
  // What the last recognition (at the point gesture, Algorithm 1's signal) saw: each cluster's label,
  // centre and points.
  struct Seen {
    int label;
    Vec3 centre;
    std::vector<float> points;
  };
  std::vector<Seen> seen;
  bool tracking = false, was_pointing = false;
  int held = -1, takes = 0;
  float worst = 0, worst_of_take = 0;
  std::size_t tracked_frames = 0;
  for (std::uint64_t f = 0; f < sim.total_frames(); ++f) {
    clock.wait_until(static_cast<std::int64_t>(f) * config.frame_period_us);
    REQUIRE(sim.grab(frame) == hal::HalStatus::kOk);
    hal::GroundTruth truth;
    hal::Skeleton skeleton;
    REQUIRE(sim.truth(f, truth) == hal::HalStatus::kOk);
    REQUIRE(sim.read(f, skeleton) == hal::HalStatus::kOk);
    objects::depth_to_points(frame.depth_mm, hal::kWidth, hal::kHeight, in, 0.001f, xyz.data());
    seg->voxelize(xyz.data(), hal::kPixels);
    seg->track_plane();
    seg->cluster();
    const bool pointing = truth.gesture == hal::Gesture::kPoint;
    if (pointing && !was_pointing) {  // the recognition signal: segment, describe, classify every cluster
      rec->gather(xyz.data(), frame.rgb, hal::kPixels, *seg);
      seen.clear();
      for (std::size_t k = 0; k < seg->cluster_count(); ++k) {
        float d[objects::kDescriptorLength];
        objects::ClassProbability best[1];
        if (rec->describe(k, d) != Status::kOk || rec->classify(d, best, 1) != Status::kOk) continue;
        Seen s{best[0].label, {}, std::vector<float>(rec->cluster_points(k), rec->cluster_points(k) + 3 * rec->cluster_size(k))};
        s.centre = rec->centre(k, best[0].label);
        seen.push_back(std::move(s));
      }
    }
    was_pointing = pointing;
    const auto& h = skeleton[hal::Joint::kRightHand];
    const Vec3 hand = h.position();
    if (truth.in_hand >= 0 && held < 0) {
      // The grasp: track the recognised object nearest the hand, from the recognition's template.
      std::size_t nearest = 0;
      float nearest_d = 1e9f;
      for (std::size_t k = 0; k < seen.size(); ++k) {
        const float d = std::hypot(seen[k].centre[0] - hand[0], seen[k].centre[1] - hand[1], seen[k].centre[2] - hand[2]);
        if (d < nearest_d) nearest_d = d, nearest = k;
      }
      REQUIRE(!seen.empty());
      const std::string taken = sim.object_name(static_cast<std::size_t>(truth.in_hand));
      CHECK_MESSAGE(std::string(model.names[seen[nearest].label]) == taken, "the object taken is recognised: " << taken);
      REQUIRE(tracker->init(seen[nearest].centre, seen[nearest].points.data(), seen[nearest].points.size() / 3, &hand) ==
              Status::kOk);
      tracking = true;
      ++takes;
      worst_of_take = 0;
    }
    if (truth.in_hand < 0 && held >= 0 && tracking) {
      MESSAGE(std::string(sim.object_name(static_cast<std::size_t>(held))) << ": largest tracking error " << worst_of_take * 100 << " cm");
      tracking = false;
    }
    held = truth.in_hand;
    if (!tracking) continue;
    objects::TrackEstimate est;
    REQUIRE(tracker->step(seg->downsampled(), seg->counts().downsampled_points, &hand, est) == Status::kOk);
    hal::sim::Pose pose;
    hal::GroundTruth unused;
    sim.choreography().at(f, pose, unused);
    const hal::sim::Vec3 c = sim.renderer().to_camera(pose.object_centre[static_cast<std::size_t>(held)]);
    const float e = std::hypot(est.position[0] - c.x, est.position[1] - c.y, est.position[2] - c.z);
    worst = std::max(worst, e);
    worst_of_take = std::max(worst_of_take, e);
    ++tracked_frames;
    CAPTURE(f);
    CAPTURE(truth.gesture);
    CHECK(e < 0.03f);
  }
  CHECK(takes == 4);  // cup, boiler (with the pour), sugar box, tea box
  MESSAGE("tracked " << tracked_frames << " frames in hand, largest error " << worst * 100 << " cm");
}

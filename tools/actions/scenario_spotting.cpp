#include "tools/actions/scenario_spotting.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "firmware_like/actions/gesture_stage.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "hal/fake/choreography.hpp"

namespace taskrec::tools {

std::vector<ScenarioSpotting> evaluate_scenarios(const io::GestureConfig& config, const std::vector<std::string>& paths) {
  auto stage = std::make_unique<runtime::GestureStage>();
  if (stage->init(config) != Status::kOk) throw std::runtime_error("the gesture stage refused the models of " + config.path);
  constexpr std::size_t D = actions::kMotionFeatures;
  std::vector<ScenarioSpotting> out;
  for (const std::string& path : paths) {
    auto scenario = std::make_unique<hal::sim::Scenario>();
    std::string error;
    if (!io::load_scenario(path, *scenario, error)) throw std::runtime_error(error);
    hal::sim::Choreography choreography;
    choreography.init(*scenario, hal::sim::KitchenLayout{}, hal::sim::BodySpec{});
    ScenarioSpotting r;
    r.path = path;
    std::vector<SimStep> steps;
    std::size_t start = 0;
    for (std::size_t k = 0; k < scenario->steps; ++k) {
      steps.push_back({scenario->script[k].gesture, start, scenario->script[k].frames, true});
      start += scenario->script[k].frames;
    }
    // The features as the stage computes them, kept to classify each step whole.
    actions::PoseSmoother smoother;
    smoother.configure(config.options.smoothing);
    actions::MotionFeatureStream features;
    std::vector<actions::MotionFeatures> f;
    std::vector<actions::GestureEvent> events;
    stage->reset();
    hal::sim::Pose pose;
    hal::GroundTruth truth;
    for (std::uint64_t t = 0; t < choreography.total_frames(); ++t) {
      choreography.at(t, pose, truth);
      hal::Skeleton s;
      s.frame = t;
      s.tracked = true;
      const hal::sim::Vec3 w[hal::kJoints] = {pose.right_hand, pose.left_hand, pose.right_elbow, pose.left_elbow,
                                              pose.torso};
      for (std::size_t j = 0; j < hal::kJoints; ++j) s.joints[j] = {w[j].x, w[j].y, w[j].z, 1.0f};
      const actions::GestureFrame& g = stage->push(s);
      if (g.has_event) events.push_back(g.event);
      f.push_back(features.push(smoother.push(runtime::to_body_pose(s))));
    }
    actions::GestureEvent last;
    while (stage->flush(last)) events.push_back(last);
    score_spotting(steps, events, r.spotting);
    r.events = events;
    for (const SimStep& st : steps) {
      std::vector<double> x;
      std::size_t n = 0;
      for (std::size_t t = st.start; t < st.start + st.frames; ++t) {
        if (!f[t].ok()) continue;
        x.insert(x.end(), f[t].value.begin(), f[t].value.begin() + D);
        ++n;
      }
      int best = -1;
      double best_ll = -INFINITY;
      for (std::size_t g = 0; g < config.models.size(); ++g) {
        const double ll = actions::log_likelihood(config.models[g], x.data(), D, n, actions::EndRule::kFinalState);
        if (ll > best_ll) {
          best_ll = ll;
          best = static_cast<int>(g);
        }
      }
      ++r.segmented.total;
      r.segmented.hits += best == static_cast<int>(st.gesture) ? 1 : 0;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace taskrec::tools

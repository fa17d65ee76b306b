#include "tools/actions/sim_users.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <random>

#include "hal/fake/choreography.hpp"
#include "hal/fake/kitchen.hpp"
#include "hal/fake/scenario.hpp"

namespace taskrec::tools {

std::vector<SimUser> make_sim_users(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
  std::vector<SimUser> users(count);
  for (std::size_t k = 0; k < count; ++k) {
    SimUser& u = users[k];
    u.seed = rng();
    u.size = uniform(0.8f, 1.2f);
    u.speed = uniform(0.75f, 1.35f);
    u.amplitude = uniform(0.8f, 1.2f);
    u.stand_offset_m = uniform(-0.06f, 0.06f);
    u.table_offset_m = uniform(-0.05f, 0.05f);
  }
  return users;
}

namespace {

constexpr std::size_t kRepetitionsPerScript = 7;  // 7 x 16 steps fit kMaxScriptGestures = 128

hal::sim::BodySpec scaled_body(const SimUser& u) {
  hal::sim::BodySpec b;
  b.shoulder_half_width *= u.size;
  b.shoulder_z *= u.size;
  b.hip_z *= u.size;
  b.torso_radius *= u.size;
  b.head_radius *= u.size;
  b.upper_arm *= u.size;
  b.forearm *= u.size;
  b.gesture_amplitude = u.amplitude;
  return b;
}

}  // namespace

SimRecording simulate_user(const SimUser& user, std::size_t repetitions, std::size_t idle_min,
                           std::size_t idle_max) {
  std::mt19937_64 rng(user.seed);
  std::normal_distribution<float> noise(0.0f, user.noise_sigma_m);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  hal::sim::KitchenLayout layout;
  layout.person_y += user.stand_offset_m;
  layout.table_top_z = layout.table_top_z * user.size + user.table_offset_m;  // a tall person's counter
  const hal::sim::BodySpec body = scaled_body(user);

  SimRecording out;
  std::array<std::uint32_t, hal::kJoints> vanished{};  // frames each joint stays missing
  auto scenario = std::make_unique<hal::sim::Scenario>();
  for (std::size_t done = 0; done < repetitions;) {
    const std::size_t reps = std::min(kRepetitionsPerScript, repetitions - done);
    hal::sim::Scenario& sc = *scenario;
    sc = hal::sim::Scenario{};
    sc.steps = 0;
    std::vector<bool> counted;
    for (std::size_t r = 0; r < reps; ++r) {
      // The scenarios' grammar (config/scenarios/*.yaml): the right hand takes an object from the rest
      // pose, pours and cuts with it in either order, and releases it; the left hand's gestures (point,
      // stop, start) and rest come anywhere between them.
      std::vector<int> order = {static_cast<int>(hal::Gesture::kTake), static_cast<int>(hal::Gesture::kPour),
                                static_cast<int>(hal::Gesture::kCut), static_cast<int>(hal::Gesture::kRelease)};
      if (unit(rng) < 0.5f) std::swap(order[1], order[2]);
      for (hal::Gesture g : {hal::Gesture::kPoint, hal::Gesture::kStop, hal::Gesture::kStart, hal::Gesture::kRest}) {
        const auto at = static_cast<std::ptrdiff_t>(unit(rng) * static_cast<float>(order.size() + 1));
        order.insert(order.begin() + std::min<std::ptrdiff_t>(at, static_cast<std::ptrdiff_t>(order.size())),
                     static_cast<int>(g));
      }
      int object = -1;
      for (int g : order) {
        if (idle_max > 0) {
          const std::size_t idle = idle_min + static_cast<std::size_t>(unit(rng) * static_cast<float>(idle_max - idle_min + 1));
          hal::sim::ScriptStep& s = sc.script[sc.steps++];
          s.gesture = hal::Gesture::kRest;
          s.frames = static_cast<std::uint32_t>(std::max<std::size_t>(1, std::min(idle, idle_max)));
          counted.push_back(false);
        }
        hal::sim::ScriptStep& s = sc.script[sc.steps++];
        s.gesture = static_cast<hal::Gesture>(g);
        const float jitter = 0.9f + 0.2f * unit(rng);
        const float frames = static_cast<float>(hal::sim::default_gesture_frames(s.gesture)) / user.speed * jitter;
        s.frames = static_cast<std::uint32_t>(std::max(12.0f, frames + 0.5f));
        const bool acts = s.gesture == hal::Gesture::kTake || s.gesture == hal::Gesture::kRelease ||
                          s.gesture == hal::Gesture::kCut || s.gesture == hal::Gesture::kPour;
        if (s.gesture == hal::Gesture::kTake) {
          object = static_cast<int>(unit(rng) * static_cast<float>(hal::sim::kKitchenObjects)) % 10;
        }
        s.object = acts ? object : -1;
        counted.push_back(true);
      }
    }
    hal::sim::Choreography choreography;
    choreography.init(sc, layout, body);
    std::size_t frame0 = out.skeleton.size();
    for (std::size_t k = 0; k < sc.steps; ++k) {
      out.steps.push_back({sc.script[k].gesture, frame0, sc.script[k].frames, counted[k]});
      frame0 += sc.script[k].frames;
    }
    hal::sim::Pose pose;
    hal::GroundTruth truth;
    for (std::uint64_t f = 0; f < choreography.total_frames(); ++f) {
      choreography.at(f, pose, truth);
      const hal::sim::Vec3 w[hal::kJoints] = {pose.right_hand, pose.left_hand, pose.right_elbow, pose.left_elbow,
                                              pose.torso};
      hal::Skeleton s;
      s.frame = out.skeleton.size();
      s.time_us = static_cast<std::int64_t>(s.frame) * 33333;
      s.tracked = true;
      for (std::size_t j = 0; j < hal::kJoints; ++j) {
        if (vanished[j] == 0 && unit(rng) < user.dropout_per_frame) {
          vanished[j] = 1 + static_cast<std::uint32_t>(unit(rng) * static_cast<float>(user.dropout_max_frames));
          vanished[j] = std::min(vanished[j], user.dropout_max_frames);
        }
        hal::JointSample& o = s.joints[j];
        const float nx = noise(rng), ny = noise(rng), nz = noise(rng);  // drawn always: the stream stays seeded
        if (vanished[j] > 0) {
          --vanished[j];
          o = hal::JointSample{};  // confidence 0, coordinates 0
          continue;
        }
        o.x = w[j].x + nx;
        o.y = w[j].y + ny;
        o.z = w[j].z + nz;
        o.confidence = 1.0f;
      }
      out.skeleton.push_back(s);
      out.truth.push_back(truth.gesture);
    }
    done += reps;
  }
  return out;
}

}  // namespace taskrec::tools

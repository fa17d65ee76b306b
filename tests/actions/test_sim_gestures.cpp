// Simulated users, the --sim protocol of taskrec-train-gestures and config/gestures.yaml's reader: the
// simulator's script is the truth (which gesture, which frames).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "firmware_like/actions/gesture_stage.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "tests/temp_path.hpp"
#include "tools/actions/scenario_spotting.hpp"
#include "tools/actions/sim_gesture_eval.hpp"
#include "tools/actions/sim_users.hpp"

using namespace taskrec;

TEST_CASE("simulated users perform every gesture repeatedly, with seeded noise and dropouts") {
  const auto users = tools::make_sim_users(3, 7);
  CHECK(users[0].size != users[1].size);
  CHECK(users[0].speed != users[1].speed);
  tools::SimUser clean = users[0];
  clean.noise_sigma_m = 1e-9f;
  clean.dropout_per_frame = 0;
  const tools::SimRecording noisy = tools::simulate_user(users[0], 5, 10, 20);
  const tools::SimRecording exact = tools::simulate_user(clean, 5, 10, 20);
  REQUIRE(noisy.skeleton.size() == exact.skeleton.size());
  REQUIRE(noisy.truth.size() == noisy.skeleton.size());
  std::array<int, hal::kGestures> count{};
  for (const auto& s : noisy.steps) count[static_cast<std::size_t>(s.gesture)] += s.instance ? 1 : 0;
  for (int c : count) CHECK(c == 5);
  // Every step's frames carry its label.
  for (const auto& s : noisy.steps) CHECK(noisy.truth[s.start + s.frames / 2] == s.gesture);
  std::size_t vanished = 0, n = 0;
  double sq = 0;
  for (std::size_t t = 0; t < noisy.skeleton.size(); ++t) {
    for (std::size_t j = 0; j < hal::kJoints; ++j) {
      if (noisy.skeleton[t].joints[j].confidence == 0) {
        ++vanished;
        continue;
      }
      sq += std::pow(noisy.skeleton[t].joints[j].x - exact.skeleton[t].joints[j].x, 2);
      ++n;
    }
  }
  CHECK(std::sqrt(sq / static_cast<double>(n)) == doctest::Approx(users[0].noise_sigma_m).epsilon(0.1));
  CHECK(vanished > 0);
  CHECK(vanished < n / 10);
}

TEST_CASE("held-out simulated users: segmented accuracy, threshold rates, calibration and spotting F1") {
  tools::SimEvalOptions o;  // 8 users, 5 train, 10 repetitions, the tool's defaults
  const tools::SimEvalResult r = tools::evaluate_sim(o);
  CHECK(r.segmented.total == 3 * o.repetitions * hal::kGestures);
  // The targets, 95 % segmented accuracy and spotting F1 0.9, for this seed (the figures over several
  // seeds are in docs/actions.md).
  CHECK(r.segmented.rate() >= 0.95);
  CHECK(r.gestures_pass.rate() >= 0.9);
  CHECK(r.non_gestures_rejected.rate() >= 0.9);
  CHECK(r.gestures_pass.rate() > r.gestures_pass_raw.rate());  // the bias lets real gestures through
  CHECK(r.ece < r.ece_exact);                                   // the temperature calibrates
  CHECK(r.spotting.f1() >= 0.9);
  // The network's per-frame posterior agrees with the truth more often than the window's.
  CHECK(r.network_frames.rate() > r.window_frames.rate());
  CHECK(std::fabs(r.spotting.mean_start_offset()) < 10);
  CHECK(std::fabs(r.spotting.mean_end_offset()) < 10);
  // The models as written to the file give the stage the same settings.
  const std::string text = io::gesture_config_to_yaml(r.config, "test");
  io::YamlNode root;
  std::string error;
  REQUIRE(io::parse_yaml(text, "gestures.yaml", root, error));
  io::GestureConfig back;
  REQUIRE_MESSAGE(io::gesture_config_from_yaml(root, "gestures.yaml", back, error), error);
  REQUIRE(back.models.size() == hal::kGestures);
  CHECK(back.names[1] == "take");
  CHECK(back.options.spotter.idle_gesture == 0);
  CHECK(back.options.threshold_bias == doctest::Approx(r.config.options.threshold_bias));
  CHECK(back.options.spotter.threshold_bias == doctest::Approx(r.config.options.spotter.threshold_bias));
  for (std::size_t g = 0; g < back.models.size(); ++g) {
    REQUIRE(back.models[g].mixtures == r.config.models[g].mixtures);
    const std::size_t last = back.models[g].mixtures - 1;  // the last component of state 2
    CHECK(back.models[g].w(2, last) == doctest::Approx(r.config.models[g].w(2, last)).epsilon(1e-8));
    for (std::size_t d = 0; d < back.models[g].dims; ++d) {
      CHECK(back.models[g].mu(2, d) == doctest::Approx(r.config.models[g].mu(2, d)).epsilon(1e-8));
      CHECK(back.models[g].var(2, d) == doctest::Approx(r.config.models[g].var(2, d)).epsilon(1e-8));
      CHECK(back.models[g].mu(2, d, last) == doctest::Approx(r.config.models[g].mu(2, d, last)).epsilon(1e-8));
      CHECK(back.models[g].var(2, d, last) == doctest::Approx(r.config.models[g].var(2, d, last)).epsilon(1e-8));
    }
  }
  auto stage = std::make_unique<runtime::GestureStage>();
  REQUIRE(stage->init(back) == Status::kOk);
  CHECK(std::string(stage->name(3)) == "cut");
}

namespace {

std::string load_error(const std::string& text) {
  const std::string path = taskrec::testing::temp_path("gestures_bad.yaml").string();
  {
    std::ofstream f(path);
    f << text;
  }
  io::GestureConfig c;
  std::string error;
  const bool ok = io::load_gesture_config(path, c, error);
  std::remove(path.c_str());
  return ok ? std::string("loaded") : error.substr(error.find(':') == std::string::npos ? 0 : path.size());
}

std::string model_text(const char* stay, const char* variance) {
  std::string row = "[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]";
  return std::string("gestures:\n  features: 16\n  window: 30\n  idle: rest\n  models:\n    - name: rest\n      states: 2\n") +
         "      stay: " + stay + "\n      mean:\n        - " + row + "\n        - " + row + "\n      variance:\n" +
         "        - [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n        - " + variance + "\n";
}

}  // namespace

TEST_CASE("config/gestures.yaml: bad input is refused with the file, the line and the field") {
  const char* ones = "[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]";
  CHECK(load_error(model_text("[0.9, 1]", ones)) == "loaded");
  CHECK(load_error(model_text("[0.9, 0.8]", ones)) ==
        ":8: `models.rest.stay` of the last state must be 1 (it ends there)");
  CHECK(load_error(model_text("[0.9, 1]", "[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, -1]")) ==
        ":14: `models.rest.variance[1][15]` = -1 is outside [0, 1e+06]");
  CHECK(load_error(model_text("[0.9, 1]", "[1, 1]")) == ":14: `models.rest.variance[1]` must be a list of 16 numbers");
  std::string unknown = model_text("[0.9, 1]", ones);
  unknown.replace(unknown.find("  window: 30"), 12, "  windw: 30");
  CHECK(load_error(unknown).find(":3: unknown key `windw` in `gestures`") == 0);
  std::string idle = model_text("[0.9, 1]", ones);
  idle.replace(idle.find("idle: rest"), 10, "idle: sleep");
  CHECK(load_error(idle) == ":4: `gestures.idle` names `sleep`, which is not a model");
  CHECK(load_error("gestures:\n  features: 14\n").find(":2: `gestures.features` = 14 is outside [16, 16]") == 0);
  const std::string missing = load_error(model_text("[0.9, 1]", ones).substr(0, 10));
  CHECK(missing != "loaded");
  // Mixtures: the weights are required, one list per state summing to one, and the rows are per component.
  std::string mix = model_text("[0.9, 1]", ones);
  mix.replace(mix.find("      stay:"), 0, "      mixtures: 2\n");
  CHECK(load_error(mix) == ":6: `models.rest.weight` is required with mixtures > 1");
  mix.replace(mix.find("      mean:"), 0, "      weight:\n        - [0.5, 0.5]\n        - [0.5, 0.6]\n");
  CHECK(load_error(mix) == ":12: `models.rest.weight[1]` must sum to 1");
  mix.replace(mix.find("[0.5, 0.6]"), 10, "[0.4, 0.6]");
  CHECK(load_error(mix) == ":14: `models.rest.mean` must list 4 rows (states x mixtures)");
  std::string one = model_text("[0.9, 1]", ones);
  one.replace(one.find("      mean:"), 0, "      weight:\n        - [1]\n        - [1]\n");
  CHECK(load_error(one) == ":10: `models.rest.weight` needs mixtures > 1");
}

TEST_CASE("config/gestures.yaml of the repository loads into the runtime's gesture stage") {
  io::GestureConfig c;
  std::string error;
  REQUIRE_MESSAGE(io::load_gesture_config(std::string(TASKREC_SOURCE_DIR) + "/config/gestures.yaml", c, error), error);
  CHECK(c.models.size() == hal::kGestures);
  for (std::size_t g = 0; g < hal::kGestures; ++g) CHECK(c.names[g] == hal::kGestureNames[g]);
  CHECK(c.options.spotter.idle_gesture == 0);
  auto stage = std::make_unique<runtime::GestureStage>();
  CHECK(stage->init(c) == Status::kOk);
}

TEST_CASE("the repository's gesture models spot the gestures of the scenario scripts") {
  io::GestureConfig c;
  std::string error;
  const std::string root = TASKREC_SOURCE_DIR;
  REQUIRE_MESSAGE(io::load_gesture_config(root + "/config/gestures.yaml", c, error), error);
  std::vector<std::string> paths;
  for (const char* name : {"prepare_tea_1", "prepare_tea_2", "prepare_food", "prepare_coffee_milk"}) {
    paths.push_back(root + "/config/scenarios/" + name + ".yaml");
  }
  const auto r = tools::evaluate_scenarios(c, paths);
  REQUIRE(r.size() == paths.size());
  tools::SpotCounts all;
  std::size_t steps = 0, right = 0;
  for (const auto& s : r) {
    CHECK(s.spotting.true_gestures == 15);  // start, stop, 4 x (point, take, release) or with pour / cut
    all.true_gestures += s.spotting.true_gestures;
    all.detections += s.spotting.detections;
    all.matched += s.spotting.matched;
    all.false_alarms += s.spotting.false_alarms;
    steps += s.segmented.total;
    right += s.segmented.hits;
    // One gesture, one event: no two events cover the same frames (the overlap suppression).
    for (std::size_t a = 0; a < s.events.size(); ++a) {
      for (std::size_t b = a + 1; b < s.events.size(); ++b) {
        const auto lo = std::max(s.events[a].start_frame, s.events[b].start_frame);
        const auto hi = std::min(s.events[a].end_frame, s.events[b].end_frame);
        const auto shorter = std::min(s.events[a].end_frame - s.events[a].start_frame,
                                      s.events[b].end_frame - s.events[b].start_frame) + 1;
        CHECK_MESSAGE(!(hi >= lo && 2 * (hi - lo + 1) > shorter), s.path << ": events " << a << " and " << b << " overlap");
      }
    }
  }
  // Floors below the measured F1 0.93 and 69 of 70 steps (docs/actions.md; 0.86-0.93 over seven seeds' models).
  CHECK(all.f1() >= 0.85);
  CHECK(static_cast<double>(right) / static_cast<double>(steps) >= 0.9);
  CHECK(all.false_alarms == 0);
}

// taskrec-score: a run's observations scored against the simulator's truth, from its events.
//   taskrec-score --events FILE (--scenario FILE | --replay DIR) [--config FILE] [--verbose]
// The truth is the scenario's (the simulated kitchen's choreography) or a recording's of the simulator
// (truth.txt). Prints the observations, and with --verbose each one with its truth and verdict, and the
// summary line taskrec prints after a run. Exit 2 on bad input (a message naming the file and line).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "firmware_like/app/scenario_config.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/score/loop_scoring.hpp"
#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tools/score/score_events.hpp"

using namespace taskrec;

namespace {

int usage() {
  std::cerr << "usage: taskrec-score --events FILE (--scenario FILE | --replay DIR) [--config FILE] [--verbose]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml";
  std::string events, scenario_path, replay_dir;
  bool verbose = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--events" && k + 1 < argc) events = argv[++k];
    else if (a == "--scenario" && k + 1 < argc) scenario_path = argv[++k];
    else if (a == "--replay" && k + 1 < argc) replay_dir = argv[++k];
    else if (a == "--config" && k + 1 < argc) config_path = argv[++k];
    else if (a == "--verbose") verbose = true;
    else return usage();
  }
  if (events.empty() || scenario_path.empty() == replay_dir.empty()) return usage();
  io::RuntimeConfig config;
  io::ModelConfig model;
  std::string error;
  if (!io::load_runtime_config(config_path, config, error) || !io::load_model_config(config.model, model, error)) {
    std::cerr << "taskrec-score: " << error << "\n";
    return 2;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(events, ec)) {
    std::cerr << "taskrec-score: " << events << ": not a regular file\n";
    return 2;
  }
  std::ifstream in(events);
  if (!in) {
    std::cerr << "taskrec-score: " << events << ": cannot be read\n";
    return 2;
  }
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);

  hal::VirtualClock clock;
  hal::sim::Scenario scenario;
  std::unique_ptr<hal::SimKitchen> sim;
  std::unique_ptr<hal::ReplayRecording> replay;
  hal::GroundTruthSource* truth = nullptr;
  if (!scenario_path.empty()) {
    if (!io::load_scenario(scenario_path, scenario, error)) {
      std::cerr << "taskrec-score: " << error << "\n";
      return 2;
    }
    sim = std::make_unique<hal::SimKitchen>(scenario, config.kinect, clock, config.frame_period_us, io::sim_layout(config));
    if (sim->open() != hal::HalStatus::kOk) {
      std::cerr << "taskrec-score: " << sim->last_error() << "\n";
      return 2;
    }
    truth = sim.get();
  } else {
    replay = std::make_unique<hal::ReplayRecording>(replay_dir, config.kinect, &clock);
    if (replay->open() != hal::HalStatus::kOk) {
      std::cerr << "taskrec-score: " << replay->last_error() << "\n";
      return 2;
    }
    if (!replay->has_truth()) {
      std::cerr << "taskrec-score: " << replay_dir << ": the recording has no truth.txt (not a simulator's)\n";
      return 2;
    }
    truth = replay.get();
  }
  tools::EventScores s;
  try {
    s = tools::score_events(lines, events, model.model, *truth);
  } catch (const std::exception& e) {
    std::cerr << "taskrec-score: " << e.what() << "\n";
    return 2;
  }
  if (verbose) {
    for (const auto& o : s.observations) {
      std::cout << "frame " << o.frame << " [" << o.start_frame << ", " << o.end_frame << "] " << o.source << " "
                << o.action << " " << o.object;
      if (o.verdict.scored) {
        std::cout << "; truth " << hal::kGestureNames[static_cast<std::size_t>(o.verdict.gesture)] << " "
                  << (o.verdict.object >= 0 ? truth->object_name(static_cast<std::size_t>(o.verdict.object)) : "-")
                  << (o.verdict.correct ? ": right" : ": wrong");
      } else {
        std::cout << "; no truth";
      }
      if (o.accepted) std::cout << "; corrected " << o.corrected_action << " " << o.corrected_object;
      std::cout << "\n";
    }
  }
  std::cout << "taskrec-score: " << events << ": " << s.observations.size() << " observations, " << s.scores.scored
            << " scored against " << s.frames << " frames of truth";
  score::write_summary(std::cout, s.scores);
  std::cout << "\n";
  return 0;
}

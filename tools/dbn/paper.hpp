#pragma once
// The paper's three experiments (Section IV): Prepare Tea I, Prepare Tea II, Prepare Food with an unknown
// object at the knife step, run with both engines.
#include <string>
#include <vector>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/io/model_config.hpp"

namespace taskrec::tools {

struct PaperSlice {
  std::size_t t = 0;
  std::string observed;                 // "take tea_box", "take unknown"
  std::vector<double> task;             // p(T_t | e_1..t), model order
  std::vector<double> next;             // p(S_{t+1} | e_1..t)
  std::vector<double> objects_before;   // the object evidence of this slice, normalised
  std::vector<double> objects_after;    // after correction by the previous prediction
  long corrected_object = -1;
  double corrected_object_p = 0.0;
};

struct PaperRun {
  std::string experiment;  // prepare_tea_1, prepare_tea_2, prepare_food
  dbn::Engine engine = dbn::Engine::kExact;
  std::vector<PaperSlice> slices;
};

struct PaperExperiment {
  std::string name;
  std::string title;
  std::vector<std::string> steps;  // `action object`, `unknown` for the unknown object
};

// The three experiments' observation sequences, as the paper gives them.
std::vector<PaperExperiment> paper_experiments();

// Runs one experiment through a TaskRecognizer with hard evidence; `take unknown` is the uniform
// object vector (every object of the paper at 0.1, `none` at 0).
// Empty when the model has every action and object the experiments observe; otherwise the first missing.
std::string paper_labels_missing(const dbn::TaskModel& model);
PaperRun run_paper_experiment(const io::ModelConfig& config, const PaperExperiment& experiment,
                              dbn::Engine engine);

}  // namespace taskrec::tools

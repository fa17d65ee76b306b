#pragma once
// Reading a task model: vocabularies, training sequences and settings (config/kitchen.yaml documents the
// format), learned by counting at load. Start-up code: allocates, reports errors as values
// "<file>:<line>: <what>" and never throws.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/dbn/learn.hpp"
#include "algo/dbn/recognizer.hpp"
#include "firmware_like/io/yaml_lite.hpp"

namespace taskrec::io {

enum class StorageSetting { kAuto, kDense, kSparse };
// The filter step's precision (dbn::Precision): `auto` is dbn::preferred_precision() (single for sparse
// models of at least capacity::kSinglePrecisionStates states), `single` needs sparse storage.
enum class PrecisionSetting { kAuto, kDouble, kSingle };

struct NamedSequence {
  std::string name;
  int line = 0;
  dbn::TrainingSequence sequence;  // ends with `nothing`
};

struct ModelConfig {
  std::string path;
  dbn::TaskModel model;
  dbn::LearnOptions learn;
  StorageSetting storage = StorageSetting::kAuto;
  PrecisionSetting precision = PrecisionSetting::kAuto;
  dbn::RecognizerOptions recognition;
  std::size_t prediction_steps = 10;
  std::vector<NamedSequence> sequences;
  // Labelled classifier outputs `TRUE OBSERVED`, when the file gives them (model.object_outputs,
  // model.action_outputs); the channels are learned from them.
  std::vector<std::string> object_outputs, action_outputs;
};

// A model file, learned. Returns false with `error` set on any problem.
bool load_model_config(const std::string& path, ModelConfig& out, std::string& error);
// The same from a parsed document (`file` names it in messages).
bool model_from_yaml(const YamlNode& root, const std::string& file, ModelConfig& out, std::string& error);

// Vocabulary helpers shared by the readers of steps: index of `name` or -1.
long find_name(const std::vector<std::string>& names, const std::string& name);

// Splits "take cup" into its action and object indices of `model`; "nothing" gives (none, none).
// On failure `error` says which word is unknown (without file and line, which the caller adds).
bool parse_step_labels(const dbn::TaskModel& model, const std::string& step, long& action, long& object,
                       std::string& error);

// Writes a model file in the format load_model_config() reads: vocabularies, settings and sequences.
// (A model is its training data plus its settings; it is learned again when loaded.)
std::string model_to_yaml(const ModelConfig& config);

}  // namespace taskrec::io

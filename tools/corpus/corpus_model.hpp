#pragma once
// A task model learned from a corpus: the vocabularies are those of the training data (objects, actions
// and tasks in order of first appearance, subtasks likewise after `nothing`), every training sequence gets
// `nothing` appended, and the tables are learned by counting (algo/dbn/learn.hpp). The result is an
// io::ModelConfig, so io::model_to_yaml() writes it as a model file every `--model` option reads.
#include <cstddef>
#include <string>
#include <unordered_map>

#include "firmware_like/io/model_config.hpp"
#include "tools/corpus/corpus.hpp"

namespace taskrec::corpus {

struct TrainSettings {
  dbn::LearnOptions learn;
  io::StorageSetting storage = io::StorageSetting::kAuto;
  dbn::RecognizerOptions recognition;
  std::size_t prediction_steps = 10;
};

struct TrainReport {
  std::size_t sequences = 0;       // trained on
  std::size_t empty_skipped = 0;   // empty sequences: nothing to learn from, counted here
};

// Throws CorpusError (naming corpus.source) when the data exceed algo/capacity.hpp or cannot be learned.
// `vocabulary`, when given, adds its labels and steps to the model's vocabularies after the training
// data's (the steps a perception system can report), without counting them: the tables come from `train`.
io::ModelConfig train_model(const Corpus& train, const TrainSettings& settings, TrainReport* report = nullptr,
                            const Corpus* vocabulary = nullptr);

// Looks up corpus labels in a model's vocabularies; -1 for a label or pair the model has not seen.
class Vocabulary {
 public:
  explicit Vocabulary(const dbn::TaskModel& model);
  long action(const std::string& name) const;
  long object(const std::string& name) const;
  long task(const std::string& name) const;
  long subtask(long action, long object) const;  // -1 when either is -1 or the pair is not a subtask
  long subtask(const Step& step) const { return subtask(action(step.action), object(step.object)); }

 private:
  std::unordered_map<std::string, long> actions_, objects_, tasks_;
  std::unordered_map<long, long> pairs_;  // action * 65536 + object -> subtask
};

}  // namespace taskrec::corpus

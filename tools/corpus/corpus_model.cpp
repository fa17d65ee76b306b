#include "tools/corpus/corpus_model.hpp"

#include <map>

#include "algo/capacity.hpp"

namespace taskrec::corpus {

namespace {

std::size_t intern(std::vector<std::string>& names, std::map<std::string, std::size_t>& index,
                   const std::string& name) {
  auto [it, fresh] = index.emplace(name, names.size());
  if (fresh) names.push_back(name);
  return it->second;
}

void check_capacity(const Corpus& c, std::size_t n, std::size_t cap, const char* what, const char* bound) {
  if (n > cap) {
    throw CorpusError(std::string(c.source).append(": the training data have ").append(std::to_string(n))
                          .append(" ").append(what).append(", more than ").append(bound).append(" = ")
                          .append(std::to_string(cap)).append(" in algo/capacity.hpp allows"));
  }
}

}  // namespace

io::ModelConfig train_model(const Corpus& train, const TrainSettings& settings, TrainReport* report,
                            const Corpus* vocabulary) {
  io::ModelConfig cfg;
  cfg.path = train.source;
  cfg.learn = settings.learn;
  cfg.storage = settings.storage;
  cfg.recognition = settings.recognition;
  cfg.prediction_steps = settings.prediction_steps;
  dbn::TaskModel& m = cfg.model;
  m.object_names = {"none"};
  m.action_names = {"none"};
  m.subtask_action = {0};
  m.subtask_object = {0};
  m.nothing = 0;
  std::map<std::string, std::size_t> objects{{"none", 0}}, actions{{"none", 0}}, tasks;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> pairs{{{0, 0}, 0}};
  TrainReport r;
  for (const Sequence& s : train.sequences) {
    const std::size_t task = intern(m.task_names, tasks, s.task);
    if (s.steps.empty()) {
      ++r.empty_skipped;
      continue;
    }
    io::NamedSequence ns;
    ns.name = s.id;
    ns.line = s.line;
    ns.sequence.task = task;
    for (const Step& st : s.steps) {
      const std::size_t a = intern(m.action_names, actions, st.action);
      const std::size_t o = intern(m.object_names, objects, st.object);
      auto [it, fresh] = pairs.emplace(std::make_pair(a, o), m.subtask_action.size());
      if (fresh) {
        m.subtask_action.push_back(static_cast<std::uint16_t>(a < 65535 ? a : 65535));
        m.subtask_object.push_back(static_cast<std::uint16_t>(o < 65535 ? o : 65535));
      }
      ns.sequence.subtasks.push_back(static_cast<std::uint32_t>(it->second));
    }
    ns.sequence.subtasks.push_back(static_cast<std::uint32_t>(m.nothing));
    cfg.sequences.push_back(std::move(ns));
    ++r.sequences;
  }
  if (cfg.sequences.empty()) throw CorpusError(train.source + ": no non-empty sequence to train on");
  if (vocabulary) {
    for (const Sequence& s : vocabulary->sequences)
      for (const Step& st : s.steps) {
        const std::size_t a = intern(m.action_names, actions, st.action);
        const std::size_t o = intern(m.object_names, objects, st.object);
        if (pairs.emplace(std::make_pair(a, o), m.subtask_action.size()).second) {
          m.subtask_action.push_back(static_cast<std::uint16_t>(a < 65535 ? a : 65535));
          m.subtask_object.push_back(static_cast<std::uint16_t>(o < 65535 ? o : 65535));
        }
      }
  }
  check_capacity(train, m.tasks(), capacity::kMaxTasks, "tasks", "kMaxTasks");
  check_capacity(train, m.objects(), capacity::kMaxObjects, "object labels (with `none`)", "kMaxObjects");
  check_capacity(train, m.actions(), capacity::kMaxActions, "action labels (with `none`)", "kMaxActions");
  check_capacity(train, m.subtasks(), capacity::kMaxSubtasks, "distinct steps (with `nothing`)", "kMaxSubtasks");
  std::vector<dbn::TrainingSequence> seqs;
  seqs.reserve(cfg.sequences.size());
  for (const io::NamedSequence& ns : cfg.sequences) seqs.push_back(ns.sequence);
  std::string detail;
  if (Status st = dbn::learn_by_counting(seqs, cfg.learn, m, &detail); st != Status::kOk) {
    throw CorpusError(std::string(train.source).append(": the model cannot be learned: ").append(to_string(st))
                          .append(": ").append(detail));
  }
  const dbn::Storage storage = settings.storage == io::StorageSetting::kDense    ? dbn::Storage::kDense
                               : settings.storage == io::StorageSetting::kSparse ? dbn::Storage::kSparse
                                                                                 : dbn::preferred_storage(m);
  if (dbn::convert_storage(m, storage) != Status::kOk) {
    throw CorpusError(train.source + ": dense storage exceeds kMaxDenseEntries; use sparse storage");
  }
  dbn::set_precision(m, dbn::preferred_precision(m));  // the model file's `precision: auto`
  if (report) *report = r;
  return cfg;
}

Vocabulary::Vocabulary(const dbn::TaskModel& m) {
  for (std::size_t k = 0; k < m.actions(); ++k) actions_.emplace(m.action_names[k], static_cast<long>(k));
  for (std::size_t k = 0; k < m.objects(); ++k) objects_.emplace(m.object_names[k], static_cast<long>(k));
  for (std::size_t k = 0; k < m.tasks(); ++k) tasks_.emplace(m.task_names[k], static_cast<long>(k));
  for (std::size_t s = 0; s < m.subtasks(); ++s) {
    pairs_.emplace(static_cast<long>(m.subtask_action[s]) * 65536 + m.subtask_object[s], static_cast<long>(s));
  }
}

namespace {
long lookup(const std::unordered_map<std::string, long>& map, const std::string& name) {
  auto it = map.find(name);
  return it == map.end() ? -1 : it->second;
}
}  // namespace

long Vocabulary::action(const std::string& name) const { return lookup(actions_, name); }
long Vocabulary::object(const std::string& name) const { return lookup(objects_, name); }
long Vocabulary::task(const std::string& name) const { return lookup(tasks_, name); }
long Vocabulary::subtask(long action, long object) const {
  if (action < 0 || object < 0) return -1;
  auto it = pairs_.find(action * 65536 + object);
  return it == pairs_.end() ? -1 : it->second;
}

}  // namespace taskrec::corpus

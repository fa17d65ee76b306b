// No heap allocation per slice: a counting operator new (firmware_like/alloc_counter.cpp) around the
// calls that run every slice in the loop.
#include <doctest/doctest.h>

#include <memory>
#include <vector>

#include "algo/dbn/context_filter.hpp"
#include "algo/dbn/learn.hpp"
#include "algo/dbn/predictor.hpp"
#include "algo/dbn/recognizer.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/events/step_event.hpp"
#include "firmware_like/io/model_config.hpp"
#include "tests/support/synthetic_model.hpp"

using namespace taskrec;
using namespace taskrec::dbn;

TEST_CASE("the allocation counter counts") {
  const std::size_t before = allocation_count();
  auto p = std::make_unique<int>(3);
  std::vector<double> v(10);
  CHECK(allocation_count() - before == 2);
}

TEST_CASE("recognizer, filter, predictor and step events allocate nothing after construction") {
  io::ModelConfig cfg;
  std::string error;
  REQUIRE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", cfg, error));
  const TaskModel& m = cfg.model;
  TaskModel dense = m;
  REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
  testing::SyntheticSpec spec;
  spec.tasks = 16;
  spec.subtasks = 256;
  const TaskModel big = testing::make_synthetic_model(spec);

  // Everything the slices use, built before counting.
  RecognizerOptions bk = cfg.recognition;
  bk.engine = Engine::kBoyenKoller;
  TaskRecognizer exact_rec(m, cfg.recognition), bk_rec(m, bk), dense_rec(dense, cfg.recognition);
  // The paper's model steps with its joint table (joint_table.hpp); the factored step of the same model too.
  REQUIRE(exact_rec.filter().uses_joint_table());
  REQUIRE(bk_rec.filter().uses_joint_table());
  REQUIRE(dense_rec.filter().uses_joint_table());
  FilterOptions factored;
  factored.joint_table = false;
  TaskFilter factored_exact(m, Engine::kExact, factored), factored_bk(m, Engine::kBoyenKoller, factored);
  TaskFilter big_filter(big, Engine::kExact);
  TaskModel big_single = big;
  REQUIRE(set_precision(big_single, Precision::kSingle) == Status::kOk);
  TaskFilter single_exact(big_single, Engine::kExact), single_bk(big_single, Engine::kBoyenKoller);
  Predictor predictor(m, 10);
  std::vector<double> sub(10 * m.subtasks()), task(10 * m.tasks());
  RemainingSequence rest;
  std::vector<char> buffer(capacity::kMaxEventBytes);
  events::JsonWriter w(buffer.data(), buffer.size());
  std::vector<Evidence> inputs(6);
  const char* steps[][2] = {{"take", "cup"}, {"take", "cup"}, {"release", "cup"}, {"take", nullptr},
                            {"release", "tea_box"}, {"pour", "boiler"}};
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    inputs[k].reset(m.objects(), m.actions());
    inputs[k].set_action(io::find_name(m.action_names, steps[k][0]));
    inputs[k].set_object(steps[k][1] ? io::find_name(m.object_names, steps[k][1]) : -1);
  }
  Evidence big_evidence;
  big_evidence.reset(big.objects(), big.actions());
  big_evidence.set_object(1);
  big_evidence.set_action(-1);
  Evidence broken = inputs[0];
  broken.object[0] = -1.0;

  const std::size_t before = allocation_count();
  std::size_t events = 0;
  for (int round = 0; round < 3; ++round) {
    for (TaskRecognizer* rec : {&exact_rec, &bk_rec, &dense_rec}) {
      rec->reset();
      for (const Evidence& e : inputs) {
        const StepReport r = rec->observe(e);
        w.clear();
        events += events::write_step_event(w, *rec, r, static_cast<long long>(events)) ? 1 : 0;
      }
      rec->observe(broken);
    }
    predictor.marginals(exact_rec.filter().belief(), 10, sub, task);
    predictor.remaining(exact_rec.filter().belief(), rest);
    predictor.completion(exact_rec.filter().belief());
    for (int k = 0; k < 5; ++k) big_filter.update(big_evidence);
    for (TaskFilter* f : {&factored_exact, &factored_bk}) {
      for (const Evidence& e : inputs) f->update(e);
      (void)f->belief();
      f->reset();
    }
    for (TaskFilter* f : {&single_exact, &single_bk}) {
      for (int k = 0; k < 5; ++k) f->update(big_evidence);
      (void)f->belief();
      if (round == 1) f->reset();
    }
  }
  const std::size_t allocations = allocation_count() - before;
  CHECK(allocations == 0);
  CHECK(events == 3 * 3 * 6);
  CHECK_FALSE(w.overflowed());
}

namespace {

// The kitchen model (`cfg`, from config/kitchen.yaml) relearned from its sequences with the Witten-Bell
// back-off of the given order, a restart and the unknown task: the allocation tests' back-off models.
TaskModel learned_kitchen(unsigned order, io::ModelConfig& cfg) {
  std::string error;
  REQUIRE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", cfg, error));
  std::vector<TrainingSequence> seqs;
  for (const auto& ns : cfg.sequences) seqs.push_back(ns.sequence);
  LearnOptions o;
  o.smoothing = Smoothing::kWittenBell;
  o.order = order;
  o.restart_rate = 0.01;
  o.unknown_prior = 0.05;
  TaskModel m = cfg.model;
  REQUIRE(learn_by_counting(seqs, o, m) == Status::kOk);
  return m;
}

}  // namespace

TEST_CASE("the back-off model's steps allocate nothing: shape, restart and unknown, double and single, both engines") {
  io::ModelConfig cfg;
  TaskModel m = learned_kitchen(1, cfg);
  REQUIRE(!m.subtask_backoff.empty());
  TaskModel single = m;
  REQUIRE(set_precision(single, Precision::kSingle) == Status::kOk);
  TaskModel dense = m;
  REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
  TaskRecognizer exact_rec(m, cfg.recognition), dense_rec(dense, cfg.recognition);
  TaskFilter single_exact(single, Engine::kExact), single_bk(single, Engine::kBoyenKoller), bk(m, Engine::kBoyenKoller);
  Predictor predictor(m, 10);
  std::vector<double> sub(10 * m.subtasks()), task(10 * m.tasks());
  RemainingSequence rest;
  std::vector<char> buffer(capacity::kMaxEventBytes);
  events::JsonWriter w(buffer.data(), buffer.size());
  Evidence e;
  e.reset(m.objects(), m.actions());
  e.set_action(io::find_name(m.action_names, "take"));
  e.set_object(io::find_name(m.object_names, "cup"));
  Evidence f = e;
  f.set_action(io::find_name(m.action_names, "release"));
  const std::size_t before = allocation_count();
  for (int round = 0; round < 3; ++round) {
    for (TaskRecognizer* rec : {&exact_rec, &dense_rec}) {
      rec->reset();
      for (int k = 0; k < 4; ++k) {
        const StepReport r = rec->observe(k % 2 ? f : e);
        w.clear();
        events::write_step_event(w, *rec, r, k);
      }
    }
    for (TaskFilter* flt : {&single_exact, &single_bk, &bk}) {
      for (int k = 0; k < 4; ++k) flt->update(k % 2 ? f : e);
      (void)flt->belief();
    }
    predictor.marginals(exact_rec.filter().belief(), 10, sub, task);
    predictor.remaining(exact_rec.filter().belief(), rest);
    predictor.completion(exact_rec.filter().belief());
  }
  CHECK(allocation_count() - before == 0);
  CHECK_FALSE(w.overflowed());
}

TEST_CASE("the order-2 context filter's steps allocate nothing: sparse and dense, restart and unknown, in the recognizer") {
  io::ModelConfig cfg;
  TaskModel m = learned_kitchen(2, cfg);
  REQUIRE(m.contexts.pairs() > 0);
  TaskModel dense = m;
  REQUIRE(convert_storage(dense, Storage::kDense) == Status::kOk);
  ContextFilter sparse_filter(m), dense_filter(dense);
  TaskRecognizer rec(m, cfg.recognition);  // its TaskFilter steps a ContextFilter
  REQUIRE(rec.filter().uses_contexts());
  std::vector<char> buffer(capacity::kMaxEventBytes);
  events::JsonWriter w(buffer.data(), buffer.size());
  Evidence e;
  e.reset(m.objects(), m.actions());
  e.set_action(io::find_name(m.action_names, "take"));
  e.set_object(io::find_name(m.object_names, "cup"));
  Evidence f = e;
  f.set_action(io::find_name(m.action_names, "release"));
  std::size_t refused = 0;
  const std::size_t before = allocation_count();
  for (int round = 0; round < 3; ++round) {
    for (ContextFilter* flt : {&sparse_filter, &dense_filter}) {
      flt->reset();
      for (int k = 0; k < 4; ++k) refused += flt->update(k % 2 ? f : e).status != Status::kOk;
    }
    rec.reset();
    for (int k = 0; k < 4; ++k) {
      const StepReport r = rec.observe(k % 2 ? f : e);
      w.clear();
      events::write_step_event(w, rec, r, k);
      (void)rec.filter().belief();
    }
  }
  CHECK(allocation_count() - before == 0);
  CHECK(refused == 0);
}

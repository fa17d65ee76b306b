// The paper's three experiments (Section IV) with both engines: what each must show.
#include <doctest/doctest.h>

#include <cmath>

#include "algo/dbn/learn.hpp"
#include "tools/dbn/paper.hpp"
#include "tools/dbn/paper_report.hpp"

using namespace taskrec;

namespace {
io::ModelConfig kitchen() {
  io::ModelConfig cfg;
  std::string error;
  const bool ok = io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", cfg, error);
  INFO(error);
  REQUIRE(ok);
  return cfg;
}
// The kitchen model as the file has it (add-alpha, the paper's learning) and learned again with the
// Witten-Bell back-off (beta 0.1, switch rate 1e-6, a restart every 1000 slices): both must show the
// paper's figures (docs/dbn.md gives each).
std::vector<io::ModelConfig> kitchen_models() {
  std::vector<io::ModelConfig> out{kitchen(), kitchen()};
  io::ModelConfig& b = out[1];
  b.learn.smoothing = dbn::Smoothing::kWittenBell;
  b.learn.backoff_scale = 0.1;
  b.learn.switch_rate = 1e-6;
  b.learn.restart_rate = 0.001;
  std::vector<dbn::TrainingSequence> seqs;
  for (const auto& ns : b.sequences) seqs.push_back(ns.sequence);
  std::string detail;
  REQUIRE_MESSAGE(dbn::learn_by_counting(seqs, b.learn, b.model, &detail) == Status::kOk, detail);
  REQUIRE(!b.model.subtask_backoff.empty());
  return out;
}
const tools::PaperExperiment& experiment(const std::vector<tools::PaperExperiment>& all, const std::string& name) {
  for (const auto& e : all)
    if (e.name == name) return e;
  FAIL("no experiment " << name);
  return all.front();
}
}  // namespace

TEST_CASE("Prepare Tea I: tea and coffee tie until the tea box, tea above 0.6 from it on") {
  for (const auto& cfg : kitchen_models()) {
    CAPTURE(dbn::to_string(cfg.learn.smoothing));
    const auto all = tools::paper_experiments();
    const long tea = io::find_name(cfg.model.task_names, "prepare_tea");
    const long coffee = io::find_name(cfg.model.task_names, "prepare_coffee");
    for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
      CAPTURE(dbn::to_string(engine));
      const auto run = tools::run_paper_experiment(cfg, experiment(all, "prepare_tea_1"), engine);
      REQUIRE(run.slices.size() == 9);
      bool box = false;
      for (const auto& s : run.slices) {
        CAPTURE(s.t);
        box |= s.observed == "take tea_box";
        if (!box) {
          CHECK(std::fabs(s.task[tea] - s.task[coffee]) <= 1e-9);
        } else {
          CHECK(s.task[tea] > 0.6);
        }
      }
      CHECK(run.slices[7].observed == "take tea_box");  // t = 8, as in the paper
      const auto checks = tools::paper_checks(cfg, run);
      CHECK(checks.next_has_both_boxes);
    }
  }
}

TEST_CASE("Prepare Tea II: recognised at t = 3 with p >= 0.99 and kept above 0.6 to the end") {
  for (const auto& cfg : kitchen_models()) {
    CAPTURE(dbn::to_string(cfg.learn.smoothing));
    const auto all = tools::paper_experiments();
    const long tea = io::find_name(cfg.model.task_names, "prepare_tea");
    for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
      CAPTURE(dbn::to_string(engine));
      const auto run = tools::run_paper_experiment(cfg, experiment(all, "prepare_tea_2"), engine);
      CHECK(run.slices[2].task[tea] >= 0.99);
      for (std::size_t t = 2; t < run.slices.size(); ++t) CHECK(run.slices[t].task[tea] > 0.6);
    }
  }
}

TEST_CASE("Prepare Food: the unknown object at the knife step is corrected to knife with p >= 0.9") {
  for (const auto& cfg : kitchen_models()) {
    CAPTURE(dbn::to_string(cfg.learn.smoothing));
    const auto all = tools::paper_experiments();
    for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
      CAPTURE(dbn::to_string(engine));
      const auto run = tools::run_paper_experiment(cfg, experiment(all, "prepare_food"), engine);
      const auto& slice = run.slices[6];
      REQUIRE(slice.observed == "take unknown");
      for (std::size_t o = 1; o < cfg.model.objects(); ++o) CHECK(slice.objects_before[o] == doctest::Approx(0.1));
      REQUIRE(slice.corrected_object >= 0);
      CHECK(cfg.model.object_names[static_cast<std::size_t>(slice.corrected_object)] == "knife");
      CHECK(slice.corrected_object_p >= 0.9);
    }
  }
}

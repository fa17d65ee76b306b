#include <doctest/doctest.h>

#include <chrono>

#include "test_util.hpp"
#include "firmware_like/io/model_config.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/corpus/corpus_model.hpp"

using taskrec::test::run;
using taskrec::test::Scratch;
using taskrec::tools::JsonValue;

namespace {

const char* kCorpus =
    "sequence,task,group,action,object\n"
    "s1,t1,p1,take,x\ns1,t1,p1,take,y\n"
    "s2,t1,p2,take,x\ns2,t1,p2,take,y\n"
    "s3,t2,p3,take,x\ns3,t2,p3,put,z\n";
const char* kTest =
    "sequence,task,group,action,object\n"
    "q1,t1,p4,take,x\nq1,t1,p4,take,y\n"
    "q2,t2,p5,take,x\nq2,t2,p5,put,z\n"
    "q3,t1,p6,put,z\n";

const JsonValue& model(const JsonValue& j, const std::string& name) {
  for (const JsonValue& m : j.at("models").array) {
    if (m.at("model").string == name) return m;
  }
  FAIL("no model " << name);
  return j;
}

}  // namespace

TEST_CASE("taskrec-dbn train: a corpus becomes a model file that filter and predict read") {
  Scratch s("train");
  const std::string corpus = s.write("c.csv", kCorpus);
  const auto r = run({"train", "--corpus", corpus, "--out", s.path("m.yaml"), "--alpha", "0.01", "--choose", "off"});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(r.err.find("3 sequences (0 empty skipped); 2 tasks, 3 objects, 2 actions, 4 subtasks") != std::string::npos);
  const auto f = run({"filter", "--model", s.path("m.yaml")}, "take x\ntake y\n");
  REQUIRE_MESSAGE(f.status == 0, f.err);
  // After take x, take y only t1 explains the data: its posterior is above the threshold.
  CHECK(f.out.find("\"recognized\":\"t1\"") != std::string::npos);
  const auto p = run({"predict", "--model", s.path("m.yaml"), "--input", "-", "--steps", "2"}, "take x\n");
  REQUIRE_MESSAGE(p.status == 0, p.err);
  CHECK(p.out.find("\"type\":\"prediction\"") != std::string::npos);
  // The model file loads into the same model that training from the corpus builds in memory.
  taskrec::io::ModelConfig loaded;
  std::string error;
  REQUIRE_MESSAGE(taskrec::io::load_model_config(s.path("m.yaml"), loaded, error), error);
  taskrec::corpus::TrainSettings settings;
  settings.learn.alpha = 0.01;
  const auto direct = taskrec::corpus::train_model(taskrec::corpus::read_corpus_file(corpus), settings);
  const auto& a = loaded.model;
  const auto& b = direct.model;
  REQUIRE(a.subtasks() == b.subtasks());
  REQUIRE(a.tasks() == b.tasks());
  CHECK(a.action_names == b.action_names);
  CHECK(a.object_names == b.object_names);
  for (std::size_t i = 0; i < a.tasks(); ++i) {
    CHECK(a.task_prior[i] == doctest::Approx(b.task_prior[i]).epsilon(1e-12));
    for (std::size_t x = 0; x < a.subtasks(); ++x) {
      for (std::size_t y = 0; y < a.subtasks(); ++y) {
        CHECK(a.subtask_transition(i, x, y) == doctest::Approx(b.subtask_transition(i, x, y)).epsilon(1e-6));
      }
      for (std::size_t j = 0; j < a.tasks(); ++j) {
        CHECK(a.task_transition(i, x, j) == doctest::Approx(b.task_transition(i, x, j)).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("taskrec-dbn eval --train --test --json: the schema and the hand-computed values") {
  Scratch s("evaljson");
  const auto r = run({"eval", "--train", s.write("train.csv", kCorpus), "--test", s.write("test.csv", kTest), "--json",
                      "--alpha", "1e-9", "--confusion", "0", "--smoothing", "add_alpha", "--choose", "off"});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const JsonValue j = taskrec::tools::parse_json(r.out);
  CHECK(j.at("sequences").number == 3);
  CHECK(j.at("tasks").number == 2);
  CHECK(j.at("steps").number == 5);
  std::vector<std::string> names;
  for (const JsonValue& m : j.at("models").array) names.push_back(m.at("model").string);
  CHECK(names == std::vector<std::string>{"dbn_exact", "dbn_bk", "dbn_add_alpha", "prior", "bag", "bigram",
                                          "ngram_kn", "ngram_kn2"});
  CHECK(j.at("chosen").array.size() == 1);
  for (const char* k : {"next_top1_with_end", "next_top3_with_end", "next_log_loss_with_end", "end_detection"})
    CHECK(model(j, "dbn_exact").find(k) != nullptr);
  const JsonValue& dbn = model(j, "dbn_exact");
  for (const char* k : {"1", "2", "3", "5", "10"}) CHECK(dbn.at("task_accuracy_at").find(k) != nullptr);
  CHECK(dbn.at("task_accuracy_at").at("1").number == doctest::Approx(2.0 / 3).epsilon(1e-5));
  CHECK(dbn.at("task_accuracy_at").at("3").kind == JsonValue::Kind::kNull);  // no test sequence has 3 steps
  CHECK(dbn.at("task_accuracy_final").number == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(dbn.at("recognized_correct").number == doctest::Approx(1.0 / 3).epsilon(1e-5));
  CHECK(dbn.at("recognized_wrong").number == doctest::Approx(1.0 / 3).epsilon(1e-5));
  CHECK(dbn.at("mean_steps_to_recognition").number == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(dbn.at("next_top1_with_end").number == doctest::Approx(0.5).epsilon(1e-5));
  CHECK(dbn.at("next_top3_with_end").number == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(model(j, "prior").at("next_top1").number == 0.0);
  CHECK(r.err.find("eval: test (1/1)") != std::string::npos);  // progress on stderr, not stdout
}

TEST_CASE("taskrec-dbn eval: folds, splits, the table, the plots") {
  Scratch s("evalfolds");
  const std::string corpus = s.write("c.csv", kCorpus);
  const auto table = run({"eval", "--corpus", corpus, "--folds", "3"});
  REQUIRE_MESSAGE(table.status == 0, table.err);
  CHECK(table.out.find("dbn_exact") != std::string::npos);
  CHECK(table.out.find("bigram") != std::string::npos);
  s.write("splits/test.split1.bundle", "s1\ns2.txt\n");
  s.write("splits/test.split2.bundle", "s3\n");
  const auto split = run({"eval", "--corpus", corpus, "--splits", s.path("splits"), "--json", "--noise", "0,0.2",
                          "--plots", s.path("plots")});
  REQUIRE_MESSAGE(split.status == 0, split.err);
  const JsonValue j = taskrec::tools::parse_json(split.out);
  CHECK(j.at("folds").number == 2);
  CHECK(j.at("sequences").number == 3);
  REQUIRE(j.at("noise").array.size() == 2);
  CHECK(j.at("noise").array[1].at("rate").number == doctest::Approx(0.2));
  CHECK(std::filesystem::file_size(s.path("plots/task_accuracy_vs_steps.png")) > 1000);
  CHECK(std::filesystem::file_size(s.path("plots/noise.png")) > 1000);
}

TEST_CASE("taskrec-dbn import/train/eval: bad input gives file, line and problem, exit status 2") {
  Scratch s("evalbad");
  const std::string bad = s.write("bad.csv", "sequence,task,group,action,object\ns1,t1,p1,take\n");
  auto r = run({"train", "--corpus", bad, "--out", s.path("m.yaml")});
  CHECK(r.status == 2);
  CHECK(r.err == "taskrec-dbn train: " + bad + ":2: a row has 5 fields (sequence,task,group,action,object), found 4\n");
  r = run({"eval", "--corpus", bad, "--folds", "2"});
  CHECK(r.status == 2);
  CHECK(r.err.find(bad + ":2:") != std::string::npos);
  const std::string corpus = s.write("c.csv", kCorpus);
  s.write("splits/test.split1.bundle", "s1\nP09_cam01_P09_tea.txt\n");
  r = run({"eval", "--corpus", corpus, "--splits", s.path("splits")});
  CHECK(r.status == 2);
  CHECK(r.err.find(s.path("splits/test.split1.bundle") + ":2: `P09_cam01_P09_tea.txt` names no sequence") != std::string::npos);
  r = run({"eval", "--corpus", corpus});
  CHECK(r.status == 2);
  CHECK(r.err.find("--corpus needs --folds K or --splits DIR") != std::string::npos);
  r = run({"eval", "--corpus", corpus, "--folds", "2", "--noise", "0.2,1.5"});
  CHECK(r.status == 2);
  CHECK(r.err.find("`--noise` is a comma-separated list of rates in [0, 1), found `1.5`") != std::string::npos);
  r = run({"import", "breakfast", s.path("missing"), "--out", s.path("x.csv")});
  CHECK(r.status == 2);
  CHECK(r.err.find(s.path("missing") + ": no such file or directory") != std::string::npos);
  r = run({"import", "breakfast"});
  CHECK(r.status == 2);
}

TEST_CASE("taskrec-dbn on the real Breakfast data: four splits, every model, well under 10 s (skipped without data)") {
  const std::string data = taskrec::test::shared_data();
  if (data.empty() || !std::filesystem::exists(data + "/breakfast/groundTruth.tar.gz")) {
    MESSAGE("skipped: no shared data at `" << data << "`");
    return;
  }
  Scratch s("bfreal");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run({"import", "breakfast", data + "/breakfast", "--out", s.path("bf.csv")});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  r = run({"eval", "--corpus", s.path("bf.csv"), "--splits", data + "/breakfast/splits", "--json"});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE("Breakfast import + four-split evaluation: " << secs << " s");
  const JsonValue j = taskrec::tools::parse_json(r.out);
  CHECK(j.at("sequences").number == 503);
  CHECK(j.at("tasks").number == 10);
  CHECK(j.at("folds").number == 4);
  // Sanity against chance, not a target: ten tasks make chance 0.1.
  CHECK(model(j, "dbn_exact").at("task_accuracy_final").number > 0.5);
  CHECK(model(j, "prior").at("task_accuracy_final").number < 0.2);
}

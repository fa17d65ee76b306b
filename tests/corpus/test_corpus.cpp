#include <doctest/doctest.h>

#include <sstream>

#include "tools/corpus/corpus.hpp"
#include "tools/corpus/corpus_model.hpp"

using namespace taskrec::corpus;

namespace {

Corpus read(const std::string& text) {
  std::istringstream in(text);
  return read_corpus(in, "c.csv");
}

// The message of the CorpusError that reading `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const CorpusError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = "sequence,task,group,action,object\n";

}  // namespace

TEST_CASE("corpus: rows become sequences, adjacent identical steps merge, the end marker and empty sequences") {
  const Corpus c = read(kHead +
                        "s1,tea,p1,take,cup\n"
                        "s1,tea,p1,take,cup\n"      // merges into the step before
                        "s1,tea,p1,pour,boiler\n"
                        "s1,tea,p1,take,cup\n"      // not adjacent to the first: a new step
                        "s1,tea,p1,none,none\n"     // end marker
                        "\n"
                        "s2,food,p2,none,none\n"    // an empty sequence
                        "s3,food,p2,cut,none\n");
  REQUIRE(c.sequences.size() == 3);
  CHECK(c.rows == 7);
  CHECK(c.merged == 1);
  CHECK(c.sequences[0].steps == std::vector<Step>{{"take", "cup"}, {"pour", "boiler"}, {"take", "cup"}});
  CHECK(c.sequences[0].line == 2);
  CHECK(c.sequences[1].steps.empty());
  CHECK(c.sequences[2].steps == std::vector<Step>{{"cut", "none"}});
  CHECK(c.steps() == 4);
  CHECK(c.tasks() == std::vector<std::string>{"tea", "food"});
}

TEST_CASE("corpus: a written corpus reads back the same, empty sequences included") {
  Corpus c;
  c.source = "mem";
  c.sequences.push_back({"a", "tea", "p1", {{"take", "cup"}, {"release", "cup"}}, 0});
  c.sequences.push_back({"b", "tea", "p2", {}, 0});
  c.sequences.push_back({"c", "food", "p2", {{"cut", "none"}}, 0});
  std::ostringstream os;
  write_corpus(os, c);
  const Corpus back = read(os.str());
  REQUIRE(back.sequences.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(back.sequences[k].id == c.sequences[k].id);
    CHECK(back.sequences[k].task == c.sequences[k].task);
    CHECK(back.sequences[k].group == c.sequences[k].group);
    CHECK(back.sequences[k].steps == c.sequences[k].steps);
  }
}

TEST_CASE("corpus: malformed input names the file, the line and the problem") {
  CHECK(error_of("seq,task,group,action,object\n").find("c.csv:1: the header must be") == 0);
  CHECK(error_of("").find("c.csv:1: empty file") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take\n").find("c.csv:2: a row has 5 fields") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take,cup,x\n").find("c.csv:2: a row has 5 fields") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take,cup\ns1,tea,p1,take up,cup\n").find("c.csv:3: `action` `take up` has the character space") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,,cup\n").find("c.csv:2: empty `action`") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take,unknown\n").find("c.csv:2: `unknown` is reserved") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,nothing,cup\n").find("c.csv:2: `nothing` is reserved") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,none,cup\n").find("c.csv:2: action `none` is only allowed") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take,cup\ns1,coffee,p1,take,box\n").find("c.csv:3: sequence `s1` has task `tea`") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take,cup\ns1,tea,p2,take,box\n").find("c.csv:3: sequence `s1` has group `p1`") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take,cup\ns2,tea,p1,take,cup\ns1,tea,p1,take,box\n")
            .find("c.csv:4: sequence `s1` (first row at line 2) continues after other sequences") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,none,none\ns1,tea,p1,take,cup\n").find("c.csv:3: sequence `s1` continues after its end marker") == 0);
  CHECK(error_of(kHead + "s1,tea,p1,take," + std::string(49, 'x') + "\n").find("c.csv:2: `object`") == 0);
  CHECK(error_of(kHead + "s1,none,p1,take,cup\n").find("c.csv:2: `none` cannot be a task") == 0);
  try {
    read_corpus_file("/nonexistent/x.csv");
    FAIL("no error");
  } catch (const CorpusError& e) {
    CHECK(std::string(e.what()) == "/nonexistent/x.csv: cannot open file: No such file or directory");
  }
}

TEST_CASE("corpus: training takes the vocabularies from the training data, in order of first appearance") {
  const Corpus c = read(kHead +
                        "a,tea,p1,take,cup\na,tea,p1,pour,boiler\n"
                        "b,food,p2,cut,none\nb,food,p2,take,cup\n"
                        "e,juice,p3,none,none\n");
  TrainReport report;
  const taskrec::io::ModelConfig cfg = train_model(c, TrainSettings{}, &report);
  const auto& m = cfg.model;
  CHECK(report.sequences == 2);
  CHECK(report.empty_skipped == 1);
  CHECK(m.task_names == std::vector<std::string>{"tea", "food", "juice"});
  CHECK(m.action_names == std::vector<std::string>{"none", "take", "pour", "cut"});
  CHECK(m.object_names == std::vector<std::string>{"none", "cup", "boiler"});
  REQUIRE(m.subtasks() == 4);  // nothing, take cup, pour boiler, cut none
  CHECK(m.subtask_name(0) == "nothing");
  CHECK(m.subtask_name(3) == "cut none");
  REQUIRE(cfg.sequences.size() == 2);
  CHECK(cfg.sequences[1].sequence.subtasks == std::vector<std::uint32_t>{3, 1, 0});
  const Vocabulary v(m);
  CHECK(v.subtask(Step{"take", "cup"}) == 1);
  CHECK(v.subtask(Step{"take", "boiler"}) == -1);  // both labels known, the pair is not
  CHECK(v.subtask(Step{"wash", "cup"}) == -1);
  CHECK(v.task("juice") == 2);
  CHECK(v.task("pizza") == -1);
}

TEST_CASE("corpus: training data over a capacity of algo/capacity.hpp are refused with the bound's name") {
  std::string text = kHead;
  for (int k = 0; k < 70; ++k) {
    const std::string n = std::to_string(k);
    text.append("s").append(n).append(",task").append(n).append(",p,take,cup\n");
  }
  try {
    train_model(read(text), TrainSettings{});
    FAIL("no error");
  } catch (const CorpusError& e) {
    CHECK(std::string(e.what()) == "c.csv: the training data have 70 tasks, more than kMaxTasks = 64 in algo/capacity.hpp allows");
  }
}

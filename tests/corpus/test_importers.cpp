#include <doctest/doctest.h>

#include <cstdlib>
#include <set>
#include <sstream>

#include "test_util.hpp"
#include "tools/corpus/importers.hpp"

using namespace taskrec::corpus;
using taskrec::test::Scratch;

namespace {

std::string frames(const std::vector<std::pair<std::string, int>>& runs) {
  std::string s;
  for (const auto& [label, n] : runs) {
    for (int k = 0; k < n; ++k) s += label + "\n";
  }
  return s;
}

std::string import_error(const std::string& format, const std::string& src) {
  std::ostringstream report;
  try {
    import_dataset(format, src, report);
  } catch (const CorpusError& e) {
    return e.what();
  }
  return "";
}

void write_breakfast(const Scratch& s, const std::string& root) {
  const std::string tea = frames({{"SIL", 3}, {"take_cup", 2}, {"add_teabag", 1}, {"pour_water", 4}, {"SIL", 2}});
  s.write(root + "/groundTruth/P01_cam01_P01_tea.txt", tea);
  s.write(root + "/groundTruth/P01_webcam01_P01_tea.txt", tea);  // another view, the same steps
  s.write(root + "/groundTruth/P01_cam01_P01_friedegg.txt",
          frames({{"SIL", 1}, {"take_eggs", 2}, {"crack_egg", 1}, {"SIL", 1}, {"crack_egg", 2}, {"put_egg2plate", 1}}));
  s.write(root + "/groundTruth/P02_cam01_P02_tea.txt", frames({{"take_cup", 1}, {"pour_water", 1}}));
  s.write(root + "/groundTruth/P02_cam02_P02_tea.txt", frames({{"take_cup", 1}}));  // a view that differs
  s.write(root + "/groundTruth/readme.md", "not an annotation file\n");
}

void check_breakfast(const Corpus& c) {
  REQUIRE(c.sequences.size() == 3);
  CHECK(c.sequences[0].id == "P01_friedegg");
  CHECK(c.sequences[0].task == "friedegg");
  CHECK(c.sequences[0].group == "P01");
  // take_eggs -> (take, egg) by hand; SIL between the two crack_egg runs dropped, so they merge.
  CHECK(c.sequences[0].steps == std::vector<Step>{{"take", "egg"}, {"crack", "egg"}, {"put", "egg"}});
  CHECK(c.sequences[1].id == "P01_tea");
  CHECK(c.sequences[1].steps == std::vector<Step>{{"take", "cup"}, {"add", "teabag"}, {"pour", "water"}});
  CHECK(c.sequences[2].id == "P02_tea");  // from cam01, the view whose name sorts first
  CHECK(c.sequences[2].steps == std::vector<Step>{{"take", "cup"}, {"pour", "water"}});
}

}  // namespace

TEST_CASE("import breakfast: frames to segments, SIL dropped and counted, one sequence per session") {
  Scratch s("bf");
  write_breakfast(s, "bf");
  std::ostringstream report;
  const Corpus c = import_breakfast(s.path("bf"), report);
  check_breakfast(c);
  const std::string r = report.str();
  CHECK(r.find("5 files (camera views), 35 frames, 19 segments") != std::string::npos);
  CHECK(r.find("dropped by rule: 6 SIL segments (12 frames)") != std::string::npos);
  CHECK(r.find("merged by the segmentation rule: 1 ") != std::string::npos);
  CHECK(r.find("2 further views of a session not used") != std::string::npos);
  CHECK(r.find("1 of them, in 1 sessions, differ from the view used: P02_cam02_P02_tea.txt") != std::string::npos);
  CHECK(r.find("1 files that are not *.txt skipped") != std::string::npos);
}

TEST_CASE("import breakfast: from groundTruth.tar.gz, read in-process, the same corpus") {
  Scratch s("bftgz");
  write_breakfast(s, "plain");
  std::filesystem::create_directories(s.path("packed"));
  const std::string cmd = "tar -czf '" + s.path("packed/groundTruth.tar.gz") + "' -C '" + s.path("plain") + "' groundTruth";
  if (std::system(cmd.c_str()) != 0) {
    MESSAGE("skipped: `tar` could not make the test archive");
    return;
  }
  std::ostringstream report;
  check_breakfast(import_breakfast(s.path("packed"), report));
}

TEST_CASE("import breakfast: unknown labels, unsplittable labels and bad file names are errors with file and line") {
  Scratch s("bferr");
  s.write("a/mapping.txt", "0 SIL\n1 take_cup\n");
  s.write("a/groundTruth/P01_cam01_P01_tea.txt", frames({{"SIL", 1}, {"take_cup", 1}, {"make_tea", 1}}));
  CHECK(import_error("breakfast", s.path("a")) == s.path("a/groundTruth/P01_cam01_P01_tea.txt") +
                                                     ":3: unknown label `make_tea` (not in mapping.txt)");
  s.write("b/groundTruth/P01_cam01_P01_tea.txt", frames({{"take_cup", 2}, {"stir", 1}}));
  CHECK(import_error("breakfast", s.path("b")) == s.path("b/groundTruth/P01_cam01_P01_tea.txt") +
                                                     ":3: label `stir` cannot be split into (verb, object)");
  s.write("c/groundTruth/tea.txt", "take_cup\n");
  CHECK(import_error("breakfast", s.path("c")).find("a Breakfast file name is") != std::string::npos);
  CHECK(import_error("breakfast", s.path("nothing_here")) == s.path("nothing_here") + ": no such file or directory");
  CHECK(import_error("kinect", s.path("c")).find("unknown import format `kinect`") == 0);
}

TEST_CASE("breakfast labels: all 48 of the README map to distinct (verb, object) pairs, SIL to none") {
  const std::string all =
      "pour_cereals pour_milk stir_cereals take_bowl pour_coffee take_cup spoon_sugar stir_coffee pour_sugar "
      "pour_oil crack_egg add_saltnpepper fry_egg take_plate put_egg2plate take_eggs butter_pan take_knife "
      "cut_orange squeeze_orange pour_juice take_glass take_squeezer spoon_powder stir_milk spoon_flour stir_dough "
      "pour_dough2pan fry_pancake put_pancake2plate pour_flour cut_fruit put_fruit2bowl peel_fruit stir_fruit "
      "cut_bun smear_butter take_topping put_toppingOnTop put_bunTogether take_butter stir_egg pour_egg2pan "
      "stirfry_egg add_teabag pour_water stir_tea";
  std::istringstream in(all);
  std::set<std::pair<std::string, std::string>> pairs;
  std::string label;
  int n = 0;
  while (in >> label) {
    const auto p = breakfast_label(label);
    CHECK_MESSAGE(!p.first.empty(), label);
    CHECK_MESSAGE(!p.second.empty(), label);
    CHECK_MESSAGE(check_label(p.first, "action").empty(), label);
    CHECK_MESSAGE(check_label(p.second, "object").empty(), label);
    pairs.insert(p);
    ++n;
  }
  CHECK(n == 47);
  CHECK(pairs.size() == 47);
  CHECK(breakfast_label("SIL").first.empty());
  CHECK(breakfast_label("put_egg2plate") == std::make_pair(std::string("put"), std::string("egg")));
  CHECK(breakfast_label("spoon_sugar") == std::make_pair(std::string("spoon"), std::string("sugar")));
  CHECK(breakfast_label("put_bunTogether") == std::make_pair(std::string("put"), std::string("bun")));
}

TEST_CASE("split-list names map to the importers' sequence ids") {
  CHECK(sequence_id_for_source("P03_cam01_P03_coffee.txt") == "P03_coffee");
  CHECK(sequence_id_for_source("P03_webcam02_P03_coffee.txt\r") == "P03_coffee");
  CHECK(sequence_id_for_source("rgb-01-1.txt") == "rgb-01-1");
  CHECK(sequence_id_for_source("P01-R03-BaconAndEggs") == "P01-R03-BaconAndEggs");
}

TEST_CASE("import egtea: sessions sorted by start time, recipe as task, participant as group, first noun") {
  Scratch s("eg");
  s.write("e/action_annotation/raw_annotations/action_labels.csv",
          "# Clip ID; Clip Prefix; Video Session; Starting Time (ms);  Ending Time (ms); Action Label; Verb Label; Noun Label(s)\n"
          "3; P02-R01-PastaSalad-200-300; P02-R01-PastaSalad; 200; 300; Cut tomato; Cut; tomato\n"
          "1; P01-R03-BaconAndEggs-500-900; P01-R03-BaconAndEggs; 500; 900; Turn on stove; Turn on; stove\n"
          "2; P01-R03-BaconAndEggs-100-400; P01-R03-BaconAndEggs; 100; 400; Transfer egg,pan; Transfer; egg,pan\n"
          "5; P02-R01-PastaSalad-150-190; P02-R01-PastaSalad; 150; 190; Divide/Pull Apart lettuce; Divide/Pull Apart; lettuce\n"
          "4; P02-R01-PastaSalad-100-150; P02-R01-PastaSalad; 100; 150; Divide/Pull Apart lettuce; Divide/Pull Apart; lettuce\n");
  std::ostringstream report;
  const Corpus c = import_egtea(s.path("e"), report);
  REQUIRE(c.sequences.size() == 2);
  CHECK(c.sequences[0].id == "P01-R03-BaconAndEggs");
  CHECK(c.sequences[0].task == "BaconAndEggs");
  CHECK(c.sequences[0].group == "P01");
  CHECK(c.sequences[0].steps == std::vector<Step>{{"transfer", "egg"}, {"turn_on", "stove"}});
  CHECK(c.sequences[1].task == "PastaSalad");
  CHECK(c.sequences[1].steps == std::vector<Step>{{"divide_pull_apart", "lettuce"}, {"cut", "tomato"}});
  CHECK(report.str().find("1 instances name several nouns") != std::string::npos);
  CHECK(report.str().find("merged by the segmentation rule: 1 ") != std::string::npos);
  CHECK(egtea_label("Divide/Pull Apart") == "divide_pull_apart");
  CHECK(egtea_label(" Turn on ") == "turn_on");

  const std::string bad = s.write("bad/action_labels.csv",
                                  "# header\n1; P01-R01-PastaSalad; 100; 200; Cut tomato; Cut; tomato\n");
  CHECK(import_error("egtea", s.path("bad")) == bad + ":2: a row has 8 `;`-separated fields, found 7");
  const std::string bad2 = s.write("bad2/action_labels.csv",
                                   "1; P01-R01-PastaSalad-1-2; P01-R01-PastaSalad; x; 200; Cut tomato; Cut; tomato\n");
  CHECK(import_error("egtea", s.path("bad2")) == bad2 + ":1: the starting time must be a whole number, found `x`");
}

TEST_CASE("import 50salads: one task, idle marks dropped and counted, into/onto targets dropped") {
  Scratch s("fs");
  s.write("f/mapping.txt", "0 cut_tomato\n1 place_tomato_into_bowl\n2 serve_salad_onto_plate\n3 action_start\n4 action_end\n5 cut\n");
  s.write("f/groundTruth/rgb-01-1.txt", frames({{"action_start", 2}, {"cut_tomato", 3}, {"place_tomato_into_bowl", 1},
                                                {"serve_salad_onto_plate", 2}, {"action_end", 1}}));
  std::ostringstream report;
  const Corpus c = import_50salads(s.path("f"), report);
  REQUIRE(c.sequences.size() == 1);
  CHECK(c.sequences[0].id == "rgb-01-1");
  CHECK(c.sequences[0].task == "salad");
  CHECK(c.sequences[0].group == "01");
  CHECK(c.sequences[0].steps == std::vector<Step>{{"cut", "tomato"}, {"place", "tomato"}, {"serve", "salad"}});
  CHECK(report.str().find("dropped by rule: 2 action_start/action_end segments (3 frames)") != std::string::npos);
  s.write("f/groundTruth/rgb-02-1.txt", frames({{"cut_tomato", 1}, {"cut", 2}}));
  CHECK(import_error("50salads", s.path("f")) == s.path("f/groundTruth/rgb-02-1.txt") +
                                                   ":2: label `cut` cannot be split into (verb, object)");
}

TEST_CASE("import epic: one sequence per video in frame order, class keys as labels, participant as group") {
  Scratch s("ep");
  s.write("k/EPIC_100_verb_classes.csv", "id,key,instances,category\n0,take,\"['take', 'grab']\",retrieve\n1,put,\"['put']\",leave\n");
  s.write("k/EPIC_100_noun_classes.csv", "id,key,instances,category\n0,tap,\"['tap']\",appliances\n1,board:chopping,\"['board:chopping']\",x\n");
  s.write("k/rulstm_ek100/training.csv", "P01_01_1,P01_01,50,60,1,1,7\nP01_01_0,P01_01,4,20,0,0,3\n");
  s.write("k/rulstm_ek100/validation.csv", "P02_03_0,P02_03,1,5,0,1,9\n");
  std::ostringstream report;
  const Corpus c = import_epic(s.path("k"), report);
  REQUIRE(c.sequences.size() == 2);
  CHECK(c.sequences[0].id == "P01_01");
  CHECK(c.sequences[0].group == "P01");
  CHECK(c.sequences[0].task == "kitchen");
  CHECK(c.sequences[0].steps == std::vector<Step>{{"take", "tap"}, {"put", "board_chopping"}});
  CHECK(c.sequences[1].steps == std::vector<Step>{{"take", "board_chopping"}});
  s.write("k/rulstm_ek100/validation.csv", "P02_03_0,P02_03,1,5,9,1,9\n");
  CHECK(import_error("epic", s.path("k")) == s.path("k/rulstm_ek100/validation.csv") + ":1: unknown verb class 9");
}

TEST_CASE("import: the real datasets (skipped without ../shared/data)") {
  const std::string data = taskrec::test::shared_data();
  if (data.empty() || !std::filesystem::exists(data + "/breakfast/groundTruth.tar.gz")) {
    MESSAGE("skipped: no shared data at `" << data << "`");
    return;
  }
  std::ostringstream report;
  const Corpus bf = import_breakfast(data + "/breakfast", report);
  CHECK(bf.sequences.size() == 503);  // the README: 503 distinct (person, task) sessions
  CHECK(bf.tasks().size() == 10);
  CHECK(report.str().find("1712 files (camera views), 3590899 frames") != std::string::npos);
  // The README: the views of 8 sessions differ (frame labels, SIL included); with SIL dropped 6 still do
  // (checked with `uniq` over the unpacked files).
  CHECK(report.str().find("in 6 sessions, differ") != std::string::npos);
  if (std::filesystem::exists(data + "/egtea_gaze_plus")) {
    const Corpus eg = import_egtea(data + "/egtea_gaze_plus", report);
    CHECK(eg.sequences.size() == 86);
    CHECK(eg.tasks().size() == 7);
  }
}

// Inputs that were accepted silently, each now refused with one line naming the file (and line) and exit
// status 2 where a tool reads them; and the exit-status rule (2 bad input, 1 an output not written).
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "algo/objects/recognizer.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace taskrec;
using namespace taskrec::testing;
namespace fs = std::filesystem;

namespace {

const std::string kSource = TASKREC_SOURCE_DIR;

// `text` with its first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string objects_error(const std::string& text) {
  const std::string path = temp_path("objects.yaml").string();
  write_bytes(path, text);
  objects::ObjectModel m;
  std::string error;
  const bool ok = io::load_objects_model(path, m, error);
  fs::remove(path);
  return ok ? std::string("(accepted)") : error;
}

std::string replay_error(const std::string& meta, const std::string& skeleton = "") {
  const std::string dir = temp_path("rec_meta").string();
  fs::create_directories(dir);
  write_bytes(dir + "/INDEX.txt", "d-0.000000-1.pgm\n");
  write_bytes(dir + "/taskrec.txt", meta);
  if (!skeleton.empty()) write_bytes(dir + "/skeleton.txt", skeleton);
  io::RuntimeConfig config;
  std::string error;
  REQUIRE(io::load_runtime_config(kSource + "/config/runtime.yaml", config, error));
  hal::ReplayRecording r(dir, config.kinect, nullptr);
  const hal::HalStatus s = r.open();
  fs::remove_all(dir);
  return s == hal::HalStatus::kOk ? std::string("(accepted)") : std::string(r.last_error());
}

}  // namespace

TEST_CASE("objects_svm.yaml: unknown fields, duplicate classes and a scale of 1e39 are refused") {
  const std::string good = read_all(kSource + "/config/objects_svm.yaml");
  REQUIRE(objects_error(good) == "(accepted)");
  CHECK(objects_error(good + "colour: blue\n").find("unknown key `colour` in `the objects model`") != std::string::npos);
  CHECK(objects_error(replaced(good, "  voxel_m:", "  voxel_size: 1\n  voxel_m:")).find("unknown key `voxel_size`") !=
        std::string::npos);
  const std::string twice = objects_error(replaced(good, "pear,", "apple,"));
  CHECK(twice.find(":6: class `apple` is listed twice (also line 6)") != std::string::npos);
  // The first scale value, whatever the trained model holds, made too large for a float.
  const std::size_t first = good.find("\nscale: [") + 9, comma = good.find(',', first);
  REQUIRE(comma != std::string::npos);
  const std::string huge = objects_error(std::string(good).replace(first, comma - first, "1e39"));
  const auto line = 1 + std::count(good.begin(), good.begin() + static_cast<long>(first), '\n');
  CHECK(huge.find(":" + std::to_string(line) + ": `scale`: `1e39` is beyond the range of a float") != std::string::npos);
}

TEST_CASE("taskrec.txt: `source toaster` is refused, naming the file and line") {
  CHECK(replay_error("source sim\n") == "(accepted)");
  CHECK(replay_error("source kinect\n") == "(accepted)");
  const std::string e = replay_error("# meta\nsource toaster\n");
  CHECK(e.find("taskrec.txt:2: source is `toaster`, expected sim or kinect") != std::string::npos);
}

TEST_CASE("skeleton.txt: a NaN joint says NaN") {
  std::string line = "0 0 1";
  for (int j = 0; j < 5; ++j) line += j == 1 ? " 0.1 nan 0.9 1" : " 0.1 0.2 0.9 1";
  const std::string e = replay_error("source sim\n", line + "\n");
  CHECK(e.find("skeleton.txt:1: left_hand.y is NaN") != std::string::npos);
  const std::string words = replay_error("source sim\n", "0 0 1 0.1 0.2\n");
  CHECK(words.find("skeleton.txt:1: expected `frame time_us tracked` and 5 x (x y z confidence), found 5 values") !=
        std::string::npos);
}

TEST_CASE("a scenario's task that the model does not have is refused: `task: prepare_pizza`") {
  hal::sim::Scenario s;
  std::string error;
  REQUIRE(io::load_scenario(kSource + "/config/scenarios/prepare_tea_1.yaml", s, error));
  const std::vector<std::string> tasks = {"prepare_food", "prepare_tea", "prepare_coffee"};
  CHECK(io::check_scenario_task(s, tasks, "s.yaml", "kitchen.yaml", error));
  s.expected_task = "prepare_pizza";
  CHECK_FALSE(io::check_scenario_task(s, tasks, "s.yaml", "kitchen.yaml", error));
  CHECK(error == "s.yaml: task `prepare_pizza` is not a task of the model kitchen.yaml (prepare_food, prepare_tea, "
                 "prepare_coffee)");
  // Through the runtime.
  const std::string pizza = temp_path("pizza.yaml").string();
  write_bytes(pizza, replaced(read_all(kSource + "/config/scenarios/prepare_tea_1.yaml"), "task: prepare_tea",
                              "task: prepare_pizza"));
  const ToolRun r = run_tool("taskrec", {"--fast", "--scenario", pizza, "--events", temp_path("pizza.jsonl").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find(pizza + ": task `prepare_pizza` is not a task of the model") != std::string::npos);
  fs::remove(pizza);
}

TEST_CASE("runtime configuration: `stages: []` is refused") {
  const std::string text = read_all(kSource + "/config/runtime.yaml");
  const std::size_t begin = text.find("  stages:\n");
  REQUIRE(begin != std::string::npos);
  std::size_t end = text.find("\n", begin + 10);
  while (end + 1 < text.size() && text.compare(end + 1, 4, "    ") == 0) end = text.find('\n', end + 1);
  const std::string copy = temp_path("runtime_no_stages.yaml").string();
  write_bytes(copy, text.substr(0, begin) + "  stages: []" + text.substr(end));
  io::RuntimeConfig c;
  std::string error;
  CHECK_FALSE(io::load_runtime_config(copy, c, error));
  const std::string line = std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(begin), '\n'));
  CHECK(error.find(copy + ":" + line + ": `stages` lists no stage") != std::string::npos);
  fs::remove(copy);
}

TEST_CASE("runtime configuration: a continuation after a stage not above it, or at offset 0, is refused") {
  const std::string text = read_all(kSource + "/config/runtime.yaml");
  const std::string copy = temp_path("runtime_after.yaml").string();
  io::RuntimeConfig c;
  std::string error;
  write_bytes(copy, replaced(text, "      after: objects         # continuation", "      after: recognize       # continuation"));
  CHECK_FALSE(io::load_runtime_config(copy, c, error));
  CHECK(error.find(": `after: recognize` must name a stage listed above") != std::string::npos);
  write_bytes(copy, replaced(text, "      offset: 1\n", "      offset: 0\n"));
  CHECK_FALSE(io::load_runtime_config(copy, c, error));
  CHECK(error.find("runs `offset` (at least 1) cycles after it") != std::string::npos);
  fs::remove(copy);
}

TEST_CASE("tools' numbers are range-checked: --frame -1, --noise nan, --smoothing 9") {
  const ToolRun f = run_tool("taskrec-sim-snapshot", {"--frame", "-1", "--out", temp_path("x.png").string()});
  CHECK(f.status == 2);
  CHECK(f.err == "taskrec-sim-snapshot: --frame -1: expected a frame number in [0, 1000000]\n");
  const ToolRun n = run_tool("taskrec-train-gestures", {"--sim", "--noise", "nan"});
  CHECK(n.status == 2);
  CHECK(n.err.rfind("taskrec-train-gestures: --noise nan: expected metres of joint noise in [0, 0.5]\n", 0) == 0);
  const ToolRun s = run_tool("taskrec-train-gestures", {"--sim", "--smoothing", "9"});
  CHECK(s.status == 2);
  CHECK(s.err.rfind("taskrec-train-gestures: --smoothing 9: expected frames of the moving average in [1, 8]\n", 0) == 0);
  CHECK(run_tool("taskrec-train-gestures", {"--sim", "--dropout", "2"}).status == 2);
  CHECK(run_tool("taskrec-dbn", {"predict", "--model", kSource + "/config/kitchen.yaml", "--input", "/dev/null",
                                 "--steps", "0"}).status == 2);
}

TEST_CASE("taskrec-dbn filter: --input naming a directory or a FIFO is refused") {
  const std::string model = kSource + "/config/kitchen.yaml";
  const std::string dir = temp_path("input_dir").string();
  fs::create_directories(dir);
  const ToolRun r = run_tool("taskrec-dbn", {"filter", "--model", model, "--input", dir});
  CHECK(r.status == 2);
  CHECK(r.err == "taskrec-dbn: " + dir + ": is a directory, not a regular file\n");
  CHECK(r.out.empty());
  const ToolRun dev = run_tool("taskrec-dbn", {"filter", "--model", model, "--input", "/dev/zero"}, 10);
  CHECK(dev.status == 2);
  CHECK(dev.err == "taskrec-dbn: /dev/zero: is a character device, not a regular file\n");
}

TEST_CASE("taskrec-dbn import egtea: an empty annotation file (0 sequences) is refused") {
  const std::string dir = temp_path("egtea_empty").string();
  fs::create_directories(dir);
  write_bytes(dir + "/action_labels.csv", "");
  const ToolRun r = run_tool("taskrec-dbn", {"import", "egtea", dir, "--out", temp_path("eg.csv").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find(dir + ": no sequence found in the egtea annotations") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("taskrec-dbn paper: a model without the paper's labels is refused, naming the file") {
  const std::string model = temp_path("no_paper_labels.yaml").string();
  std::string text = read_all(kSource + "/config/kitchen.yaml");
  for (std::size_t at; (at = text.find("tea_box")) != std::string::npos;) text.replace(at, 7, "tea_bag");
  write_bytes(model, text);
  const ToolRun r = run_tool("taskrec-dbn", {"paper", "--model", model, "--out", temp_path("paper_out").string()});
  CHECK(r.status == 2);
  CHECK(r.err == "taskrec-dbn paper: " + model + ": the model has no object `tea_box`, which the paper's "
                                                 "prepare_tea_1 observes\n");
  fs::remove(model);
}

TEST_CASE("exit status: an output that cannot be written is 1, bad input 2 (taskrec-plot)") {
  const std::string events = temp_path("plot_events.jsonl").string();
  write_bytes(events, R"({"type":"step","seq":0,"t":1,"observed":{"action":"take","object":"cup"},"task":{"a":1},"next":[]})"
                      "\n");
  const std::string blocker = temp_path("plot_blocker").string();
  write_bytes(blocker, "a file where the folder should be");
  const ToolRun out = run_tool("taskrec-plot", {events, "--out", blocker + "/plots"});
  CHECK(out.status == 1);
  const ToolRun in = run_tool("taskrec-plot", {blocker, "--out", temp_path("plots_ok").string()});
  CHECK(in.status == 2);
  fs::remove(events);
  fs::remove(blocker);
}

TEST_CASE("taskrec --record into an existing recording is refused unless --overwrite, which leaves no stale frame") {
  const std::string dir = temp_path("rec_twice").string();
  fs::remove_all(dir);
  const auto depth_frames = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".pgm";
    return n;
  };
  REQUIRE(run_tool("taskrec", {"--fast", "--frames", "30", "--record", dir, "--events", dir + ".1.jsonl"}, 60).status == 0);
  const std::size_t first = depth_frames();
  REQUIRE(first > 10);
  const std::string index = read_all(dir + "/INDEX.txt");
  const ToolRun again = run_tool("taskrec", {"--fast", "--frames", "10", "--record", dir, "--events", dir + ".2.jsonl"}, 60);
  CHECK(again.status == 2);
  CHECK(again.err == "taskrec: " + dir + ": holds a recording already (INDEX.txt); --overwrite replaces it\n");
  CHECK(read_all(dir + "/INDEX.txt") == index);  // untouched
  const ToolRun over = run_tool("taskrec", {"--fast", "--frames", "10", "--record", dir, "--overwrite", "--events",
                                            dir + ".3.jsonl"}, 60);
  CHECK(over.status == 0);
  std::size_t listed = 0;
  std::istringstream in(read_all(dir + "/INDEX.txt"));
  for (std::string line; std::getline(in, line);) listed += line.rfind("d-", 0) == 0;
  CHECK(listed < first);
  CHECK(depth_frames() == listed);  // the old recording's other frames are gone
  fs::remove_all(dir);
}

TEST_CASE("exit status: an output that cannot be written is 1 for taskrec and taskrec-dbn import, train, eval --plots") {
  const std::string blocker = temp_path("out_blocker").string();
  write_bytes(blocker, "a file where a folder should be");
  const ToolRun events = run_tool("taskrec", {"--fast", "--frames", "3", "--quiet", "--events", blocker + "/e.jsonl"});
  CHECK(events.status == 1);
  CHECK(lines(events.err) == 1);
  const ToolRun out = run_tool("taskrec", {"--fast", "--frames", "3", "--quiet", "--out", blocker + "/run"});
  CHECK(out.status == 1);
  const ToolRun record = run_tool("taskrec", {"--fast", "--frames", "3", "--quiet", "--record", blocker + "/rec"});
  CHECK(record.status == 1);
  CHECK(record.err.find(blocker + "/rec") != std::string::npos);
  // A small corpus, then each of its outputs under the file.
  const std::string csv = temp_path("exit_corpus.csv").string();
  write_bytes(csv, "sequence,task,group,action,object\n"
                   "s1,tea,g1,take,cup\ns1,tea,g1,pour,kettle\ns2,tea,g2,take,cup\ns2,tea,g2,pour,kettle\n"
                   "s3,coffee,g1,take,mug\ns3,coffee,g1,pour,pot\ns4,coffee,g2,take,mug\ns4,coffee,g2,pour,pot\n");
  const ToolRun train = run_tool("taskrec-dbn", {"train", "--corpus", csv, "--out", blocker + "/m.yaml"});
  INFO(train.err);
  CHECK(train.status == 1);
  // (after its report of what it chose) one line naming the output
  CHECK(train.err.find("taskrec-dbn train: " + blocker + "/m.yaml: cannot open for writing\n") != std::string::npos);
  const ToolRun bad = run_tool("taskrec-dbn", {"train", "--corpus", blocker + "/none.csv", "--out", temp_path("m.yaml").string()});
  CHECK(bad.status == 2);
  const std::string eg = temp_path("exit_eg").string();
  fs::create_directories(eg);
  write_bytes(eg + "/action_labels.csv", "1; P01-R01-PastaSalad-1-2; P01-R01-PastaSalad; 100; 200; Cut tomato; Cut; tomato\n");
  const ToolRun import = run_tool("taskrec-dbn", {"import", "egtea", eg, "--out", blocker + "/c.csv"});
  INFO(import.err);
  CHECK(import.status == 1);
  const ToolRun plots = run_tool("taskrec-dbn", {"eval", "--corpus", csv, "--folds", "2", "--plots", blocker + "/p"});
  INFO(plots.err);
  CHECK(plots.status == 1);
  CHECK(plots.err.find(blocker + "/p") != std::string::npos);
  fs::remove_all(eg);
  fs::remove(csv);
  fs::remove(blocker);
}

namespace {

// The command prefix that runs a tool without CAP_SYS_NICE and CAP_IPC_LOCK, with no RLIMIT_RTPRIO and a
// small RLIMIT_MEMLOCK: capsh when root (whose capabilities would grant both), the tool itself otherwise.
// "" when neither can take the permissions away.
std::string without_realtime_permissions() {
  if (::geteuid() != 0) return "bash -c 'ulimit -r 0; ulimit -l 64; exec \"$0\" \"$@\"' ";
  if (std::system("command -v capsh > /dev/null 2>&1") != 0) return "";
  return "capsh --drop=cap_sys_nice,cap_ipc_lock -- -c 'ulimit -r 0; ulimit -l 64; exec \"$0\" \"$@\"' ";
}

}  // namespace

TEST_CASE("taskrec --realtime without the permissions: one line for each, naming it, and `required` makes it fatal") {
  const std::string prefix = without_realtime_permissions();
  if (prefix.empty()) {
    MESSAGE("skipped: root without capsh cannot drop the permissions the real-time mode needs");
    return;
  }
  const std::string base = temp_path("realtime").string();
  const auto run = [&](const std::vector<std::string>& args) {
    std::string cmd = "timeout 60 " + prefix + "'" + bin("taskrec") + "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " > '" + base + ".out' 2> '" + base + ".err' < /dev/null";
    const int raw = std::system(cmd.c_str());
    ToolRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = read_all(base + ".err");
    return r;
  };
  const ToolRun warned = run({"--fast", "--frames", "5", "--quiet", "--realtime", "--events", "/dev/null"});
  INFO(warned.err);
  CHECK(warned.status == 0);
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer intercepts mlockall() and returns success without locking (its shadow memory could not
  // be locked), so under it only the scheduling permission is missing.
  CHECK(lines(warned.err) == 1);
#else
  CHECK(lines(warned.err) == 2);
  CHECK(warned.err.find("taskrec: realtime: mlockall(MCL_CURRENT | MCL_FUTURE) failed") != std::string::npos);
  CHECK(warned.err.find("needs CAP_IPC_LOCK") != std::string::npos);
#endif
  CHECK(warned.err.find("taskrec: realtime: sched_setscheduler(SCHED_FIFO) failed") != std::string::npos);
  CHECK(warned.err.find("needs CAP_SYS_NICE") != std::string::npos);
  // The same with `realtime.required: 1`: exit 2, after those lines, one saying why it does not start.
  std::string yaml = read_all(std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml");
  const std::string config_dir = std::string(TASKREC_SOURCE_DIR) + "/config/";
  for (const char* k : {"model: kitchen.yaml", "scenario: scenarios/prepare_tea_2.yaml", "gestures: gestures.yaml",
                        "objects: objects_svm.yaml"}) {
    const std::string key = k;
    const auto at = yaml.find(key);
    REQUIRE(at != std::string::npos);
    const std::size_t colon = key.find(' ') + 1;
    yaml.replace(at + colon, key.size() - colon, config_dir + key.substr(colon));
  }
  const auto at = yaml.find("  required: 0");
  REQUIRE(at != std::string::npos);
  yaml.replace(at, 13, "  required: 1");
  const std::string config = base + ".yaml";
  write_bytes(config, yaml);
  const ToolRun refused = run({"--config", config, "--fast", "--frames", "5", "--quiet", "--realtime", "--events", "/dev/null"});
  INFO(refused.err);
  CHECK(refused.status == 2);
  CHECK(refused.err.find("sets `realtime.required`: not starting without it") != std::string::npos);
  for (const char* ext : {".out", ".err", ".yaml"}) fs::remove(base + ext);
}

#include "tools/dbn/dbn_cli.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "algo/dbn/predictor.hpp"
#include "firmware_like/events/step_event.hpp"
#include "firmware_like/io/model_config.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/evidence_input.hpp"
#include "tools/dbn/paper.hpp"
#include "tools/dbn/paper_report.hpp"
#include "tools/eval/eval_cli.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

namespace taskrec::tools {

namespace {

constexpr int kUsageError = 2;

const char* kUsage =
    "usage: taskrec-dbn <command> [options]\n"
    "  filter  --model FILE [--engine exact|bk] [--input FILE|-]\n"
    "          one JSON event per observation line (README, \"Events\")\n"
    "  predict --model FILE --input FILE [--steps N] [--engine exact|bk]\n"
    "          n-step marginals, most probable remaining sequence, expected steps to completion\n"
    "  paper   [--model FILE] --out DIR\n"
    "          the paper's three experiments with both engines: DIR/summary.json and PNG figures\n";

struct Args {
  std::string command;
  std::map<std::string, std::string> options;
};

// --key value pairs after the command; returns false with a message on anything else.
bool parse_args(const std::vector<std::string>& args, const std::vector<std::string>& allowed, Args& out,
                std::ostream& err) {
  if (args.empty()) {
    err << kUsage;
    return false;
  }
  out.command = args[0];
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    bool known = false;
    for (const std::string& name : allowed) known |= a == name;
    if (!known) {
      err << "taskrec-dbn " << hal::excerpt(out.command) << ": unknown option `" << hal::excerpt(a) << "`\n" << kUsage;
      return false;
    }
    if (k + 1 >= args.size()) {
      err << "taskrec-dbn " << out.command << ": `" << a << "` needs a value\n";
      return false;
    }
    out.options[a] = args[++k];
  }
  return true;
}

std::optional<io::ModelConfig> load_model(const Args& a, std::ostream& err, bool required) {
  auto it = a.options.find("--model");
  std::string path;
  if (it != a.options.end()) {
    path = it->second;
  } else if (required) {
    err << "taskrec-dbn " << a.command << ": --model FILE is required\n";
    return std::nullopt;
  } else {
    path = std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml";
  }
  io::ModelConfig cfg;
  std::string error;
  if (!io::load_model_config(path, cfg, error)) {
    err << "taskrec-dbn: " << error << "\n";
    return std::nullopt;
  }
  if (auto e = a.options.find("--engine"); e != a.options.end()) {
    if (e->second == "exact") {
      cfg.recognition.engine = dbn::Engine::kExact;
    } else if (e->second == "bk") {
      cfg.recognition.engine = dbn::Engine::kBoyenKoller;
    } else {
      err << "taskrec-dbn: --engine is exact or bk, found `" << hal::excerpt(e->second) << "`\n";
      return std::nullopt;
    }
  }
  return cfg;
}

// The observation stream: a file, or standard input for `-` or no --input.
struct Input {
  std::string name = "<stdin>";
  std::istream* stream = nullptr;
  std::unique_ptr<std::istringstream> file;
};

bool open_input(const Args& a, std::istream& in, Input& input, std::ostream& err, bool required) {
  auto it = a.options.find("--input");
  if (it == a.options.end() || it->second == "-") {
    if (required && it == a.options.end()) {
      err << "taskrec-dbn " << a.command << ": --input FILE is required\n";
      return false;
    }
    input.stream = &in;
    return true;
  }
  input.name = it->second;
  // A regular file of bounded size: a directory or a FIFO is refused, never read as an empty stream.
  std::string text, error;
  if (hal::read_whole_file(it->second, hal::kMaxTextFileBytes, text, error) != hal::HalStatus::kOk) {
    err << "taskrec-dbn: " << error << "\n";
    return false;
  }
  input.file = std::make_unique<std::istringstream>(std::move(text));
  input.stream = input.file.get();
  return true;
}

// Calls `on_evidence` for each observation line; stops with exit status 2 at the first bad line.
template <typename F>
int for_each_evidence(const dbn::TaskModel& m, Input& input, std::ostream& err, F&& on_evidence) {
  std::string line;
  dbn::Evidence e;
  for (long number = 1; std::getline(*input.stream, line); ++number) {
    std::string error;
    const LineKind kind = parse_evidence_line(m, line, e, error);
    if (kind == LineKind::kBlank) continue;
    if (kind == LineKind::kError) {
      err << "taskrec-dbn: " << input.name << ":" << number << ": " << error << "\n";
      return kUsageError;
    }
    on_evidence(e, number);
  }
  return 0;
}

int run_filter(const Args& a, std::istream& in, std::ostream& out, std::ostream& err) {
  auto cfg = load_model(a, err, true);
  if (!cfg) return kUsageError;
  Input input;
  if (!open_input(a, in, input, err, false)) return kUsageError;
  dbn::TaskRecognizer rec(cfg->model, cfg->recognition);
  std::vector<char> buffer(capacity::kMaxEventBytes);
  events::JsonWriter w(buffer.data(), buffer.size());
  long long seq = 0;
  const int status = for_each_evidence(cfg->model, input, err, [&](const dbn::Evidence& e, long) {
    const dbn::StepReport r = rec.observe(e);
    w.clear();
    if (events::write_step_event(w, rec, r, seq)) {
      out << w.view() << '\n';
      ++seq;
    }
  });
  out.flush();
  if (!out) {
    err << "taskrec-dbn: cannot write the output\n";
    return 1;
  }
  return status;
}

int run_predict(const Args& a, std::istream& in, std::ostream& out, std::ostream& err) {
  auto cfg = load_model(a, err, true);
  if (!cfg) return kUsageError;
  std::size_t steps = cfg->prediction_steps;
  if (auto it = a.options.find("--steps"); it != a.options.end()) {
    unsigned long long v = 0;
    if (!parse_count(it->second, 1, capacity::kMaxPredictionSteps, v)) {
      err << "taskrec-dbn predict: --steps is a whole number from 1 to " << capacity::kMaxPredictionSteps
          << ", found `" << hal::excerpt(it->second) << "`\n";
      return kUsageError;
    }
    steps = static_cast<std::size_t>(v);
  }
  Input input;
  if (!open_input(a, in, input, err, true)) return kUsageError;
  const dbn::TaskModel& m = cfg->model;
  dbn::TaskRecognizer rec(m, cfg->recognition);
  long skipped = 0;
  const int status = for_each_evidence(m, input, err, [&](const dbn::Evidence& e, long) {
    skipped += rec.observe(e).accepted ? 0 : 1;
  });
  if (status != 0) return status;
  dbn::Predictor predictor(m, steps);
  const auto belief = rec.filter().belief();
  std::vector<double> subtasks(steps * m.subtasks()), tasks(steps * m.tasks());
  predictor.marginals(belief, steps, subtasks, tasks);
  dbn::RemainingSequence rest;
  predictor.remaining(belief, rest);
  const dbn::Completion completion = predictor.completion(belief);

  std::vector<char> buffer(capacity::kMaxEventBytes * (steps + 1));
  events::JsonWriter w(buffer.data(), buffer.size());
  const double threshold = cfg->recognition.report_threshold;
  w.begin_object();
  w.key("type");
  w.string("prediction");
  w.key("t");
  w.integer(static_cast<long long>(rec.filter().slices()));
  w.key("skipped");
  w.integer(skipped);
  w.key("task");
  w.begin_object();
  for (std::size_t i = 0; i < m.tasks(); ++i) {
    w.key(m.task_names[i]);
    w.number(rec.filter().task_belief()[i]);
  }
  w.end_object();
  w.key("steps");
  w.begin_array();
  for (std::size_t n = 0; n < steps; ++n) {
    w.begin_object();
    w.key("n");
    w.integer(static_cast<long long>(n + 1));
    w.key("task");
    w.begin_object();
    for (std::size_t i = 0; i < m.tasks(); ++i) {
      w.key(m.task_names[i]);
      w.number(tasks[n * m.tasks() + i]);
    }
    w.end_object();
    w.key("subtask");
    events::write_subtask_list(w, m, &subtasks[n * m.subtasks()], threshold);
    w.end_object();
  }
  w.end_array();
  w.key("remaining");
  w.begin_object();
  w.key("sequence");
  w.begin_array();
  for (std::size_t k = 0; k < rest.length; ++k) w.string(m.subtask_name(rest.subtask[k]));
  w.end_array();
  w.key("task");
  if (rest.length > 0) {
    w.string(m.task_names[rest.task[rest.length - 1]]);
  } else {
    w.null();
  }
  w.key("p");
  w.number(rest.probability);
  w.key("reached_nothing");
  w.boolean(rest.reached_nothing);
  w.end_object();
  w.key("expected_steps_to_completion");
  w.number(completion.expected_steps);
  w.key("completion_tail");
  w.number(completion.tail);
  w.end_object();
  out << w.view() << '\n';
  return out ? 0 : 1;
}

int run_paper(const Args& a, std::ostream& out, std::ostream& err) {
  auto cfg = load_model(a, err, false);
  if (!cfg) return kUsageError;
  auto it = a.options.find("--out");
  if (it == a.options.end()) {
    err << "taskrec-dbn paper: --out DIR is required\n";
    return kUsageError;
  }
  // The experiments observe the paper's labels: a model without them is refused, naming the file.
  const std::string model_path =
      a.options.count("--model") ? a.options.at("--model") : std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml";
  if (const std::string missing = paper_labels_missing(cfg->model); !missing.empty()) {
    err << "taskrec-dbn paper: " << model_path << ": " << missing << "\n";
    return kUsageError;
  }
  std::vector<PaperRun> runs;
  for (const PaperExperiment& ex : paper_experiments()) {
    for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
      runs.push_back(run_paper_experiment(*cfg, ex, engine));
    }
  }
  std::string error;
  std::vector<std::string> written;
  if (!write_paper_report(*cfg, runs, it->second, written, error)) {
    err << "taskrec-dbn paper: " << error << "\n";
    return 1;
  }
  for (const std::string& f : written) out << f << "\n";
  return 0;
}

}  // namespace

int dbn_main(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? err : out) << kUsage << kCorpusUsage;
    return args.empty() ? kUsageError : 0;
  }
  Args a;
  const std::string& cmd = args[0];
  if (cmd == "filter") {
    if (!parse_args(args, {"--model", "--engine", "--input"}, a, err)) return kUsageError;
    return run_filter(a, in, out, err);
  }
  if (cmd == "predict") {
    if (!parse_args(args, {"--model", "--engine", "--input", "--steps"}, a, err)) return kUsageError;
    return run_predict(a, in, out, err);
  }
  if (cmd == "paper") {
    if (!parse_args(args, {"--model", "--out"}, a, err)) return kUsageError;
    return run_paper(a, out, err);
  }
  if (is_corpus_command(cmd)) return corpus_main(args, out, err);  // import, train, eval: tools/eval/
  err << "taskrec-dbn: unknown command `" << hal::excerpt(cmd) << "`\n" << kUsage;
  return kUsageError;
}

}  // namespace taskrec::tools

#include "tools/eval/eval_cli.hpp"

#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include "tools/corpus/corpus_model.hpp"
#include "tools/corpus/importers.hpp"
#include "tools/corpus/recordings_corpus.hpp"
#include "tools/eval/eval.hpp"
#include "tools/eval/experiments.hpp"

namespace taskrec::tools {

const char* kCorpusUsage =
    "  import  FORMAT SRC --out FILE.csv        FORMAT: breakfast | egtea | 50salads | epic\n"
    "          a dataset in its own format -> the plain corpus (docs/real-data.md); the report on stderr\n"
    "  train   (--corpus FILE.csv | --recordings DIR...) --out MODEL.yaml [--alpha A] [--confusion C]\n"
    "          [--engine exact|bk] [--storage auto|dense|sparse] [--threshold P] [LEARNING] [--calibrate RATE]\n"
    "          a model file every --model option reads (hyper-parameters by inner cross-validation unless\n"
    "          --choose off; deviation threshold calibrated on errors injected at RATE, default 0.1, 0: none);\n"
    "          --recordings: each recording's labels.txt is one sequence of its task (docs/hal.md)\n"
    "  eval    (--train FILE.csv --test FILE.csv | --corpus FILE.csv (--folds K [--group-by group|sequence]\n"
    "          | --splits DIR)) [--alpha A] [--confusion C] [--threshold P] [--noise R,R,...] [--seed N]\n"
    "          [--switch EPS] [LEARNING] [--unknown-task on|off] [--switches N] [--errors RATE]\n"
    "          [--json] [--plots DIR] [--title TEXT]\n"
    "          the DBN against the prior, bag, bigram and Kneser-Ney baselines (--switch: also the DBN with a\n"
    "          fixed task switching rate EPS)\n"
    "  LEARNING: [--smoothing witten_bell|deleted_interpolation|add_alpha] [--backoff-scale B]\n"
    "          [--global-share G] [--restart R] [--unknown-prior P] [--choose on|off] [--task-switching ...]\n"
    "          [--order 1|2] [--context-scale B2] (order 2: the two previous subtasks as context, exact engine)\n";

namespace {

constexpr int kUsageError = 2;
constexpr int kOutputFailed = 1;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  bool json = false;
  bool has(const std::string& k) const { return values.count(k) != 0; }
  const std::string& get(const std::string& k) const { return values.at(k); }
};

Options parse(const std::vector<std::string>& args, const std::vector<std::string>& allowed, std::size_t positional) {
  Options o;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--json") {
      bool ok = false;
      for (const std::string& n : allowed) ok |= n == a;
      if (!ok) throw UsageError("unknown option `--json`");
      o.json = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      if (o.positional.size() >= positional) throw UsageError("unexpected argument `" + a + "`");
      o.positional.push_back(a);
      continue;
    }
    bool known = false;
    for (const std::string& n : allowed) known |= n == a;
    if (!known) throw UsageError("unknown option `" + a + "`");
    if (k + 1 >= args.size()) throw UsageError("`" + a + "` needs a value");
    o.values[a] = args[++k];
  }
  if (o.positional.size() != positional) {
    throw UsageError(std::string("expected ").append(std::to_string(positional)).append(" arguments before the options"));
  }
  return o;
}

double number(const Options& o, const std::string& key, double lo, double hi, double fallback) {
  if (!o.has(key)) return fallback;
  const std::string& s = o.get(key);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << "`" << key << "` is a number in [" << lo << ", " << hi << "], found `" << s << "`";
    throw UsageError(os.str());
  }
  return v;
}

// `--choose on|off`: hyper-parameters by inner cross-validation (on, the default) or as given.
bool choose_flag(const Options& o) {
  if (!o.has("--choose")) return true;
  if (o.get("--choose") == "on") return true;
  if (o.get("--choose") == "off") return false;
  throw UsageError("`--choose` is on or off, found `" + o.get("--choose") + "`");
}

corpus::TrainSettings settings(const Options& o) {
  corpus::TrainSettings s;
  s.learn.alpha = number(o, "--alpha", 1e-12, 1e6, s.learn.alpha);
  s.learn.object_confusion = s.learn.action_confusion =
      number(o, "--confusion", 0.0, 0.999, s.learn.object_confusion);
  s.recognition.recognized_threshold = number(o, "--threshold", 0.5, 1.0, s.recognition.recognized_threshold);
  if (o.has("--engine")) {
    if (o.get("--engine") == "exact") s.recognition.engine = dbn::Engine::kExact;
    else if (o.get("--engine") == "bk") s.recognition.engine = dbn::Engine::kBoyenKoller;
    else throw UsageError("`--engine` is exact or bk, found `" + o.get("--engine") + "`");
  }
  if (o.has("--task-switching")) {
    const std::string& v = o.get("--task-switching");
    if (v == "per_subtask") s.learn.task_switching = dbn::TaskSwitching::kPerSubtask;
    else if (v == "pooled") s.learn.task_switching = dbn::TaskSwitching::kPooled;
    else throw UsageError("`--task-switching` is per_subtask or pooled, found `" + v + "`");
  }
  if (o.has("--smoothing")) {
    const std::string& v = o.get("--smoothing");
    if (v == "witten_bell") s.learn.smoothing = dbn::Smoothing::kWittenBell;
    else if (v == "deleted_interpolation") s.learn.smoothing = dbn::Smoothing::kDeletedInterpolation;
    else if (v == "add_alpha") s.learn.smoothing = dbn::Smoothing::kAddAlpha;
    else throw UsageError("`--smoothing` is witten_bell, deleted_interpolation or add_alpha, found `" + v + "`");
  }
  s.learn.backoff_scale = number(o, "--backoff-scale", 1e-9, 1e9, s.learn.backoff_scale);
  s.learn.global_share = number(o, "--global-share", 0.0, 1.0, s.learn.global_share);
  s.learn.restart_rate = number(o, "--restart", 0.0, 0.999, s.learn.restart_rate);
  s.learn.order = static_cast<unsigned>(number(o, "--order", 1.0, 2.0, s.learn.order));
  if (s.learn.order != 1 && s.learn.order != 2) throw UsageError("`--order` is 1 or 2");
  s.learn.context_scale = number(o, "--context-scale", 1e-9, 1e9, s.learn.context_scale);
  s.learn.unknown_prior = number(o, "--unknown-prior", 0.0, 0.999, s.learn.unknown_prior);
  if (o.has("--storage")) {
    const std::string& v = o.get("--storage");
    if (v == "auto") s.storage = io::StorageSetting::kAuto;
    else if (v == "dense") s.storage = io::StorageSetting::kDense;
    else if (v == "sparse") s.storage = io::StorageSetting::kSparse;
    else throw UsageError("`--storage` is auto, dense or sparse, found `" + v + "`");
  }
  return s;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw corpus::OutputError(path + ": cannot open for writing");
  f << text;
  f.flush();
  if (!f) throw corpus::OutputError(path + ": cannot write");
}

int run_import(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options o = parse(args, {"--out"}, 2);
  if (!o.has("--out")) throw UsageError("--out FILE.csv is required");
  const corpus::Corpus c = corpus::import_dataset(o.positional[0], o.positional[1], err);
  corpus::write_corpus_file(o.get("--out"), c);
  err << "  wrote " << o.get("--out") << ": " << c.sequences.size() << " sequences, " << c.steps() << " steps, "
      << c.tasks().size() << " tasks\n";
  out << o.get("--out") << "\n";
  return 0;
}

int run_train(const std::vector<std::string>& all_args, std::ostream& out, std::ostream& err) {
  // --recordings takes every folder up to the next option; the other options one value each.
  std::vector<std::string> args, recordings;
  for (std::size_t k = 0; k < all_args.size(); ++k) {
    if (all_args[k] != "--recordings") {
      args.push_back(all_args[k]);
      continue;
    }
    const std::size_t before = recordings.size();
    while (k + 1 < all_args.size() && all_args[k + 1].rfind("--", 0) != 0) recordings.push_back(all_args[++k]);
    if (recordings.size() == before) throw UsageError("`--recordings` needs at least one recording folder");
  }
  const Options o = parse(args, {"--corpus", "--out", "--alpha", "--confusion", "--engine", "--storage", "--threshold",
                                 "--task-switching", "--smoothing", "--backoff-scale", "--global-share", "--restart",
                                 "--unknown-prior", "--choose", "--calibrate", "--order", "--context-scale"},
                          0);
  if (o.has("--corpus") == !recordings.empty()) throw UsageError("one of --corpus FILE.csv and --recordings DIR... is required");
  if (!o.has("--out")) throw UsageError("--out MODEL is required");
  const corpus::Corpus c = recordings.empty() ? corpus::read_corpus_file(o.get("--corpus"))
                                              : corpus::corpus_from_recordings(recordings);
  corpus::TrainReport report;
  corpus::TrainSettings ts = settings(o);
  if (choose_flag(o)) {
    const eval::Chosen chosen = eval::choose_hyperparameters(c, ts);
    ts = eval::with_chosen(ts, chosen);
    err << "train: chosen by inner cross-validation: backoff_scale " << chosen.backoff_scale << ", global_share "
        << chosen.global_share << ", switch_rate " << chosen.switch_rate << ", order " << chosen.order
        << ", context_scale " << chosen.context_scale << "\n";
  }
  const double calibrate = number(o, "--calibrate", 0.0, 0.5, 0.1);
  if (calibrate > 0 && ts.learn.smoothing != dbn::Smoothing::kAddAlpha) {
    ts.recognition.deviation_threshold = eval::calibrate_deviation(c, ts, calibrate, 1);
    err << "train: deviation_threshold " << ts.recognition.deviation_threshold << " (best F1 on errors injected at "
        << calibrate << " of held-out training steps)\n";
  }
  const io::ModelConfig cfg = corpus::train_model(c, ts, &report);
  write_file(o.get("--out"), io::model_to_yaml(cfg));
  err << "train: " << c.source << ": " << c.rows << " rows, " << c.merged
      << " merged by the segmentation rule, " << report.sequences << " sequences (" << report.empty_skipped
      << " empty skipped); " << cfg.model.tasks() << " tasks, " << cfg.model.objects() - 1 << " objects, "
      << cfg.model.actions() - 1 << " actions, " << cfg.model.subtasks() << " subtasks, "
      << dbn::to_string(cfg.model.storage) << " storage\n";
  out << o.get("--out") << "\n";
  return 0;
}

int run_eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options o = parse(args,
                          {"--train", "--test", "--corpus", "--folds", "--group-by", "--splits", "--alpha",
                           "--confusion", "--threshold", "--noise", "--seed", "--json", "--plots", "--title", "--switch",
                           "--task-switching", "--smoothing", "--backoff-scale", "--global-share", "--restart",
                           "--unknown-prior", "--choose", "--unknown-task", "--switches", "--errors", "--order",
                           "--context-scale"},
                          0);
  eval::EvalOptions opt;
  opt.train = settings(o);
  opt.choose = choose_flag(o);
  if (o.has("--unknown-task")) {
    if (o.get("--unknown-task") != "on" && o.get("--unknown-task") != "off") throw UsageError("`--unknown-task` is on or off");
    opt.unknown_task = o.get("--unknown-task") == "on";
  }
  opt.unknown_prior = number(o, "--unknown-prior", 1e-9, 0.999, opt.unknown_prior);
  opt.train.learn.unknown_prior = 0.0;  // the closed-world models; --unknown-prior is the experiment's
  const double switches = number(o, "--switches", 0, 1e6, 0);
  if (switches != static_cast<double>(static_cast<std::size_t>(switches))) throw UsageError("`--switches` is a whole number");
  opt.switches = static_cast<std::size_t>(switches);
  opt.errors = number(o, "--errors", 0.0, 0.5, 0.0);
  opt.seed = static_cast<unsigned long long>(number(o, "--seed", 0, 1e15, 1));
  opt.switch_rate = number(o, "--switch", 0.0, 0.999, 0.0);
  if (o.has("--noise")) {
    std::istringstream in(o.get("--noise"));
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const double r = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(r >= 0.0 && r < 1.0)) {
        throw UsageError("`--noise` is a comma-separated list of rates in [0, 1), found `" + item + "`");
      }
      opt.noise.push_back(r);
    }
  }
  std::vector<eval::Fold> folds;
  std::string title;
  if (o.has("--train") || o.has("--test")) {
    if (!o.has("--train") || !o.has("--test") || o.has("--corpus")) {
      throw UsageError("give --train FILE and --test FILE together, or --corpus FILE");
    }
    eval::Fold f;
    f.name = "test";
    f.train = corpus::read_corpus_file(o.get("--train"));
    f.test = corpus::read_corpus_file(o.get("--test"));
    folds.push_back(std::move(f));
    title = o.get("--test");
  } else {
    if (!o.has("--corpus")) throw UsageError("give --corpus FILE (with --folds K or --splits DIR) or --train and --test");
    const corpus::Corpus c = corpus::read_corpus_file(o.get("--corpus"));
    if (c.merged) err << "eval: " << c.source << ": " << c.merged << " rows merged by the segmentation rule\n";
    title = c.source;
    if (o.has("--splits")) {
      if (o.has("--folds")) throw UsageError("give --folds or --splits, not both");
      folds = eval::folds_from_splits(c, o.get("--splits"), err);
    } else {
      if (!o.has("--folds")) throw UsageError("--corpus needs --folds K or --splits DIR");
      const double k = number(o, "--folds", 2, 1000, 2);
      if (k != static_cast<double>(static_cast<std::size_t>(k))) throw UsageError("`--folds` is a whole number");
      std::string by = o.has("--group-by") ? o.get("--group-by") : "group";
      if (by != "group" && by != "sequence") throw UsageError("`--group-by` is group or sequence, found `" + by + "`");
      folds = eval::folds_by_group(c, static_cast<std::size_t>(k), by == "sequence");
    }
  }
  if (o.has("--title")) title = o.get("--title");
  const eval::EvalResult r = eval::run_eval(folds, opt, err);
  if (o.json) {
    eval::write_json(out, r);
  } else {
    eval::write_table(out, r);
  }
  if (o.has("--plots")) {
    for (const std::string& p : eval::write_plots(o.get("--plots"), r, title)) err << "eval: wrote " << p << "\n";
  }
  err << "eval: " << r.sequences << " test sequences in " << r.folds << " folds, " << r.seconds << " s\n";
  out.flush();
  return out ? 0 : 1;
}

}  // namespace

bool is_corpus_command(const std::string& c) { return c == "import" || c == "train" || c == "eval"; }

int corpus_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const std::string cmd = args.empty() ? "" : args[0];
  try {
    if (cmd == "import") return run_import(args, out, err);
    if (cmd == "train") return run_train(args, out, err);
    if (cmd == "eval") return run_eval_command(args, out, err);
    err << "taskrec-dbn: unknown command `" << cmd << "`\n";
    return kUsageError;
  } catch (const UsageError& e) {
    err << "taskrec-dbn " << cmd << ": " << e.what() << "\nusage:\n" << kCorpusUsage;
    return kUsageError;
  } catch (const corpus::OutputError& e) {
    err << "taskrec-dbn " << cmd << ": " << e.what() << "\n";
    return kOutputFailed;
  } catch (const corpus::CorpusError& e) {
    err << "taskrec-dbn " << cmd << ": " << e.what() << "\n";
    return kUsageError;
  }
}

}  // namespace taskrec::tools

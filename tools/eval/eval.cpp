#include "tools/eval/eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <random>
#include <set>
#include <sstream>

#include "tools/common/plot.hpp"
#include "tools/corpus/importers.hpp"

namespace taskrec::eval {

namespace fs = std::filesystem;
using corpus::Corpus;
using corpus::CorpusError;

std::vector<Fold> folds_by_group(const Corpus& c, std::size_t k, bool by_sequence) {
  if (k < 2) throw CorpusError(c.source + ": --folds needs at least 2 folds");
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t s = 0; s < c.sequences.size(); ++s) {
    groups[by_sequence ? c.sequences[s].id : c.sequences[s].group].push_back(s);
  }
  if (groups.size() < k) {
    throw CorpusError(std::string(c.source).append(": ").append(std::to_string(groups.size()))
                          .append(by_sequence ? " sequences" : " groups").append(" cannot make ")
                          .append(std::to_string(k)).append(" folds"));
  }
  std::vector<std::pair<std::string, std::vector<std::size_t>>> order(groups.begin(), groups.end());
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.second.size() > b.second.size(); });
  std::vector<std::vector<std::size_t>> members(k);
  for (const auto& [name, seqs] : order) {
    std::size_t best = 0;
    for (std::size_t f = 1; f < k; ++f) best = members[f].size() < members[best].size() ? f : best;
    members[best].insert(members[best].end(), seqs.begin(), seqs.end());
  }
  std::vector<Fold> folds(k);
  for (std::size_t f = 0; f < k; ++f) {
    std::vector<bool> in_test(c.sequences.size(), false);
    for (std::size_t s : members[f]) in_test[s] = true;
    folds[f].name = std::string("fold ").append(std::to_string(f + 1));
    folds[f].train.source = c.source + " (" + folds[f].name + " training part)";
    folds[f].test.source = c.source + " (" + folds[f].name + " test part)";
    for (std::size_t s = 0; s < c.sequences.size(); ++s) {
      (in_test[s] ? folds[f].test : folds[f].train).sequences.push_back(c.sequences[s]);
    }
  }
  return folds;
}

std::vector<Fold> folds_from_splits(const Corpus& c, const std::string& dir, std::ostream& log) {
  std::map<std::string, std::size_t> ids;
  for (std::size_t s = 0; s < c.sequences.size(); ++s) ids.emplace(c.sequences[s].id, s);
  std::vector<Fold> folds;
  for (int n = 1;; ++n) {
    const fs::path p = fs::path(dir) / (std::string("test.split").append(std::to_string(n)).append(".bundle"));
    if (!fs::exists(p)) break;
    std::ifstream in(p);
    if (!in) throw CorpusError(p.string() + ": cannot open file");
    std::vector<bool> in_test(c.sequences.size(), false);
    std::string line;
    for (long number = 1; std::getline(in, line); ++number) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      const std::string id = corpus::sequence_id_for_source(line);
      auto it = ids.find(id);
      if (it == ids.end()) {
        throw CorpusError(std::string(p.string()).append(":").append(std::to_string(number)).append(": `")
                              .append(line).append("` names no sequence of ").append(c.source)
                              .append(" (looked for `").append(id).append("`)"));
      }
      in_test[it->second] = true;
    }
    Fold f;
    f.name = std::string("split ").append(std::to_string(n));
    f.train.source = c.source + " (" + f.name + " training part)";
    f.test.source = c.source + " (" + f.name + " test part)";
    std::set<std::string> train_groups, test_groups;
    for (std::size_t s = 0; s < c.sequences.size(); ++s) {
      (in_test[s] ? f.test : f.train).sequences.push_back(c.sequences[s]);
      (in_test[s] ? test_groups : train_groups).insert(c.sequences[s].group);
    }
    std::size_t shared = 0;
    for (const std::string& g : test_groups) shared += train_groups.count(g);
    if (shared) log << "warning: " << p.string() << ": " << shared << " groups are on both sides of the split\n";
    if (f.test.sequences.empty()) throw CorpusError(p.string() + ": the split's test part is empty");
    if (f.train.sequences.empty()) throw CorpusError(p.string() + ": the split leaves nothing to train on");
    folds.push_back(std::move(f));
  }
  if (folds.empty()) throw CorpusError(dir + ": no test.split1.bundle");
  return folds;
}

std::vector<TestSequence> make_test_set(const Corpus& test, const io::ModelConfig& cfg, double rate,
                                        unsigned long long seed, std::size_t* unseen_steps,
                                        std::size_t* unseen_tasks) {
  const corpus::Vocabulary v(cfg.model);
  const dbn::TaskModel& m = cfg.model;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  auto corrupt = [&](long label, std::size_t n) -> long {
    if (rate <= 0.0 || coin(rng) >= rate) return label;
    if (label < 0) return static_cast<long>(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng));
    const std::size_t k = std::uniform_int_distribution<std::size_t>(0, n - 2)(rng);
    return static_cast<long>(k >= static_cast<std::size_t>(label) ? k + 1 : k);
  };
  std::vector<TestSequence> out;
  out.reserve(test.sequences.size());
  for (const corpus::Sequence& s : test.sequences) {
    TestSequence t;
    t.task = v.task(s.task);
    if (t.task < 0 && unseen_tasks) ++*unseen_tasks;
    for (const corpus::Step& st : s.steps) {
      const long a = v.action(st.action), o = v.object(st.object);
      const long truth = v.subtask(a, o);
      if (truth < 0 && unseen_steps) ++*unseen_steps;
      t.truth.push_back(truth);
      Observation obs;
      obs.action = corrupt(a, m.actions());
      obs.object = corrupt(o, m.objects());
      obs.subtask = v.subtask(obs.action, obs.object);
      t.observed.push_back(obs);
    }
    out.push_back(std::move(t));
  }
  return out;
}

EvalResult run_eval(const std::vector<Fold>& folds, const EvalOptions& opt, std::ostream& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  EvalResult r;
  r.folds = folds.size();
  const std::vector<std::string> names = {"dbn_exact", "dbn_bk",  "dbn_add_alpha", "prior",
                                          "bag",       "bigram",  "ngram_kn",      "ngram_kn2"};
  for (const std::string& n : names) r.models.push_back({n, {}});
  if (opt.switch_rate > 0) r.models.push_back({"dbn_exact_switch", {}});
  for (double rate : opt.noise) {
    NoiseResult nr;
    nr.rate = rate;
    for (const char* n : {"dbn_exact", "dbn_exact_corrected", "bigram"}) nr.models.push_back({n, {}});
    r.noise.push_back(std::move(nr));
  }
  std::set<std::string> tasks;
  const double threshold = opt.train.recognition.recognized_threshold;
  UnknownTaskScores unknown_scores;
  SwitchScores switch_scores;
  std::array<ErrorScores, 3> error_scores;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    const Fold& fold = folds[f];
    for (const corpus::Sequence& s : fold.test.sequences) {
      tasks.insert(s.task);
      ++r.sequences;
      r.steps += s.steps.size();
    }
    // The hyper-parameters from the training part alone.
    Chosen chosen = initial_choice(opt.train);
    if (opt.choose) chosen = choose_hyperparameters(fold.train, opt.train);
    corpus::TrainSettings settings = with_chosen(opt.train, chosen);
    if (opt.errors > 0) {
      chosen.deviation_threshold = calibrate_deviation(fold.train, settings, opt.errors, opt.seed * 4099ULL + f);
      settings.recognition.deviation_threshold = chosen.deviation_threshold;
    }
    r.chosen.push_back(chosen);
    corpus::TrainReport tr;
    const io::ModelConfig cfg = corpus::train_model(fold.train, settings, &tr);
    corpus::TrainSettings paper = opt.train;
    paper.learn.smoothing = dbn::Smoothing::kAddAlpha;
    paper.learn.unknown_prior = 0.0;
    const io::ModelConfig add_alpha = corpus::train_model(fold.train, paper);
    const std::vector<TestSequence> test =
        make_test_set(fold.test, cfg, 0.0, opt.seed, &r.unseen_test_steps, &r.unseen_test_tasks);
    std::vector<std::unique_ptr<EvalModel>> models;
    models.push_back(make_dbn(cfg, {dbn::Engine::kExact, 0.0, false, cfg.recognition.correction_floor}, "dbn_exact"));
    models.push_back(make_dbn(cfg, {dbn::Engine::kBoyenKoller, 0.0, false, cfg.recognition.correction_floor}, "dbn_bk"));
    models.push_back(make_dbn(add_alpha, {dbn::Engine::kExact, 0.0, false, cfg.recognition.correction_floor}, "dbn_add_alpha"));
    models.push_back(make_prior(cfg));
    models.push_back(make_bag(cfg));
    models.push_back(make_bigram(cfg));
    models.push_back(make_ngram_kn(cfg, 3));
    models.push_back(make_ngram_kn(cfg, 2));
    io::ModelConfig switching;
    if (opt.switch_rate > 0) {
      corpus::TrainSettings fixed = opt.train;
      fixed.learn.task_switching = dbn::TaskSwitching::kFixed;
      fixed.learn.switch_rate = opt.switch_rate;
      switching = corpus::train_model(fold.train, fixed);
      models.push_back(make_dbn(switching, {dbn::Engine::kExact, 0.0, false, cfg.recognition.correction_floor}, "dbn_exact_switch"));
    }
    const long nothing = static_cast<long>(cfg.model.nothing);
    for (std::size_t k = 0; k < models.size(); ++k) {
      Metrics m;
      evaluate_model(*models[k], test, threshold, m, nothing);
      r.models[k].metrics.add(m);
    }
    if (opt.unknown_task) {
      corpus::TrainSettings u = settings;
      u.learn.unknown_prior = opt.unknown_prior;
      unknown_task_fold(fold, u, unknown_scores);
    }
    if (opt.switches > 0) switch_fold(fold, settings, opt.switches, opt.seed * 7ULL + f, switch_scores);
    if (opt.errors > 0) {
      errors_fold(fold, settings, opt.errors, chosen.deviation_threshold, opt.seed * 13ULL + f * 1009, error_scores);
    }
    for (std::size_t n = 0; n < opt.noise.size(); ++n) {
      const double rate = opt.noise[n];
      const std::vector<TestSequence> noisy = make_test_set(fold.test, cfg, rate, opt.seed * 1000003ULL + f * 101 + n);
      std::vector<std::unique_ptr<EvalModel>> nm;
      nm.push_back(make_dbn(cfg, {dbn::Engine::kExact, rate, false, cfg.recognition.correction_floor}, "dbn_exact"));
      nm.push_back(make_dbn(cfg, {dbn::Engine::kExact, rate, true, cfg.recognition.correction_floor}, "dbn_exact_corrected"));
      nm.push_back(make_bigram(cfg));
      for (std::size_t k = 0; k < nm.size(); ++k) {
        Metrics m;
        evaluate_model(*nm[k], noisy, threshold, m, nothing);
        r.noise[n].models[k].metrics.add(m);
      }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char buf[200];
    std::snprintf(buf, sizeof buf, "eval: %s (%zu/%zu): trained on %zu sequences (%zu empty skipped), tested %zu; %.2f s\n",
                  fold.name.c_str(), f + 1, folds.size(), tr.sequences, tr.empty_skipped, fold.test.sequences.size(), secs);
    progress << buf << std::flush;
  }
  r.tasks = tasks.size();
  r.has_unknown = opt.unknown_task;
  r.unknown_task = unknown_scores.result();
  r.has_switch = opt.switches > 0;
  r.switching = switch_scores.result();
  r.has_errors = opt.errors > 0;
  r.error_rate = opt.errors;
  for (std::size_t k = 0; k < 3; ++k) r.errors[k] = error_scores[k].result();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

std::string fmt(double v, const char* f = "%.3f") {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void model_json(std::ostream& out, const ModelResult& mr) {
  const Metrics& m = mr.metrics;
  out << "{\"model\":\"" << mr.model << "\",\"task_accuracy_at\":{";
  for (std::size_t k = 0; k < kAccuracySteps.size(); ++k) {
    out << (k ? "," : "") << '"' << kAccuracySteps[k] << "\":" << json_number(m.accuracy_at(k));
  }
  out << "},\"task_accuracy_final\":" << json_number(m.accuracy_final())
      << ",\"recognized_correct\":" << json_number(m.share_correct())
      << ",\"recognized_wrong\":" << json_number(m.share_wrong())
      << ",\"mean_steps_to_recognition\":" << json_number(m.mean_steps_to_recognition())
      << ",\"next_top1\":" << json_number(m.next_top1()) << ",\"next_top3\":" << json_number(m.next_top3())
      << ",\"next_log_loss\":" << json_number(m.next_log_loss())
      << ",\"next_top1_with_end\":" << json_number(m.next_top1_with_end())
      << ",\"next_top3_with_end\":" << json_number(m.next_top3_with_end())
      << ",\"next_log_loss_with_end\":" << json_number(m.next_log_loss_with_end())
      << ",\"end_detection\":{\"precision\":" << json_number(m.end_precision())
      << ",\"recall\":" << json_number(m.end_recall()) << "}"
      << ",\"next_predictions\":" << m.next_count
      << ",\"next_unseen\":" << m.next_unseen << ",\"task_accuracy_by_step\":[";
  std::size_t last = 0;  // the curve up to the longest test sequence
  for (std::size_t t = 0; t < kCurveSteps; ++t) last = m.curve_count[t] > 0 ? t + 1 : last;
  for (std::size_t t = 0; t < last; ++t) out << (t ? "," : "") << json_number(m.curve(t));
  out << "]}";
}

}  // namespace

void write_json(std::ostream& out, const EvalResult& r) {
  out << "{\"sequences\":" << r.sequences << ",\"tasks\":" << r.tasks << ",\"steps\":" << r.steps
      << ",\"folds\":" << r.folds << ",\"unseen_test_steps\":" << r.unseen_test_steps
      << ",\"unseen_test_tasks\":" << r.unseen_test_tasks << ",\"seconds\":" << json_number(r.seconds)
      << ",\"models\":[";
  for (std::size_t k = 0; k < r.models.size(); ++k) {
    if (k) out << ',';
    model_json(out, r.models[k]);
  }
  out << "]";
  if (!r.noise.empty()) {
    out << ",\"noise\":[";
    for (std::size_t n = 0; n < r.noise.size(); ++n) {
      out << (n ? "," : "") << "{\"rate\":" << json_number(r.noise[n].rate) << ",\"models\":[";
      for (std::size_t k = 0; k < r.noise[n].models.size(); ++k) {
        if (k) out << ',';
        model_json(out, r.noise[n].models[k]);
      }
      out << "]}";
    }
    out << "]";
  }
  out << ",\"chosen\":[";
  for (std::size_t f = 0; f < r.chosen.size(); ++f) {
    const Chosen& c = r.chosen[f];
    out << (f ? "," : "") << "{\"fold\":" << f + 1 << ",\"backoff_scale\":" << json_number(c.backoff_scale)
        << ",\"global_share\":" << json_number(c.global_share) << ",\"switch_rate\":" << json_number(c.switch_rate)
        << ",\"order\":" << c.order << ",\"context_scale\":" << json_number(c.context_scale)
        << ",\"inner_objective\":" << json_number(c.objective);
    if (r.has_errors) out << ",\"deviation_threshold\":" << json_number(c.deviation_threshold);
    out << "}";
  }
  out << "]";
  if (r.has_unknown) {
    const UnknownTaskResult& u = r.unknown_task;
    out << ",\"unknown_task\":{\"auroc\":" << json_number(u.auroc) << ",\"unknown_recall\":"
        << json_number(u.unknown_recall) << ",\"false_unknown_rate\":" << json_number(u.false_unknown_rate)
        << ",\"positives\":" << u.positives << ",\"negatives\":" << u.negatives << "}";
  }
  if (r.has_switch) {
    const SwitchResult& w = r.switching;
    out << ",\"switch\":{\"accuracy_after_switch\":" << json_number(w.accuracy_after_switch)
        << ",\"mean_steps_to_recognise_second\":" << json_number(w.mean_steps_to_recognise_second)
        << ",\"recognised_share\":" << json_number(w.recognised_share)
        << ",\"single_task_loss\":" << json_number(w.single_task_loss) << ",\"streams\":" << w.streams << "}";
  }
  if (r.has_errors) {
    out << ",\"errors\":{\"rate\":" << json_number(r.error_rate);
    for (ErrorKind k : kErrorKinds) {
      const ErrorKindResult& e = r.errors[static_cast<std::size_t>(k)];
      out << ",\"" << to_string(k) << "\":{\"auroc\":" << json_number(e.auroc) << ",\"precision\":"
          << json_number(e.precision) << ",\"recall\":" << json_number(e.recall) << ",\"f1\":" << json_number(e.f1)
          << ",\"errors\":" << e.errors << ",\"steps\":" << e.steps << "}";
    }
    out << "}";
  }
  out << "}\n";
}

void write_table(std::ostream& out, const EvalResult& r) {
  out << "sequences " << r.sequences << ", tasks " << r.tasks << ", steps " << r.steps << ", folds " << r.folds
      << ", test steps unseen in training " << r.unseen_test_steps << ", " << fmt(r.seconds, "%.2f") << " s\n";
  char line[400];
  std::snprintf(line, sizeof line, "%-20s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s %7s\n", "model", "acc@1",
                "acc@2", "acc@3", "acc@5", "acc@10", "final", "rec_ok", "rec_no", "steps", "next1", "next3", "logloss");
  auto rows = [&](const std::vector<ModelResult>& models) {
    out << line;
    for (const ModelResult& mr : models) {
      const Metrics& m = mr.metrics;
      char row[400];
      std::snprintf(row, sizeof row, "%-20s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s %7s\n", mr.model.c_str(),
                    fmt(m.accuracy_at(0)).c_str(), fmt(m.accuracy_at(1)).c_str(), fmt(m.accuracy_at(2)).c_str(),
                    fmt(m.accuracy_at(3)).c_str(), fmt(m.accuracy_at(4)).c_str(), fmt(m.accuracy_final()).c_str(),
                    fmt(m.share_correct()).c_str(), fmt(m.share_wrong()).c_str(),
                    fmt(m.mean_steps_to_recognition(), "%.2f").c_str(), fmt(m.next_top1()).c_str(),
                    fmt(m.next_top3()).c_str(), fmt(m.next_log_loss()).c_str());
      out << row;
    }
  };
  rows(r.models);
  for (const NoiseResult& n : r.noise) {
    out << "\nnoise " << fmt(n.rate, "%.2f") << "\n";
    rows(n.models);
  }
  out << "\nnext step with the end marker (next1/next3/logloss _with_end), end detection (precision, recall):\n";
  for (const ModelResult& mr : r.models) {
    char row[300];
    const Metrics& m = mr.metrics;
    std::snprintf(row, sizeof row, "%-20s %6s %6s %7s   end %6s %6s\n", mr.model.c_str(), fmt(m.next_top1_with_end()).c_str(),
                  fmt(m.next_top3_with_end()).c_str(), fmt(m.next_log_loss_with_end()).c_str(),
                  fmt(m.end_precision()).c_str(), fmt(m.end_recall()).c_str());
    out << row;
  }
  out << "\nchosen by inner cross-validation on each training part:\n";
  for (std::size_t f = 0; f < r.chosen.size(); ++f) {
    const Chosen& c = r.chosen[f];
    char row[300];
    std::snprintf(row, sizeof row, "  fold %zu: backoff_scale %g, global_share %g, switch_rate %g, order %u, context_scale %g (inner objective %.4f)",
                  f + 1, c.backoff_scale, c.global_share, c.switch_rate, c.order, c.context_scale, c.objective);
    out << row;
    if (r.has_errors) out << ", deviation_threshold " << fmt(c.deviation_threshold);
    out << "\n";
  }
  if (r.has_unknown) {
    const UnknownTaskResult& u = r.unknown_task;
    out << "\nunknown task (leave one task out): auroc " << fmt(u.auroc) << ", unknown_recall " << fmt(u.unknown_recall)
        << ", false_unknown_rate " << fmt(u.false_unknown_rate) << " (" << u.positives << " unknown, " << u.negatives
        << " known)\n";
  }
  if (r.has_switch) {
    const SwitchResult& w = r.switching;
    out << "\nswitch (" << w.streams << " joined streams): accuracy_after_switch " << fmt(w.accuracy_after_switch)
        << ", mean_steps_to_recognise_second " << fmt(w.mean_steps_to_recognise_second, "%.2f") << " (recognised in "
        << fmt(w.recognised_share) << "), single_task_loss " << fmt(w.single_task_loss, "%.4f") << "\n";
  }
  if (r.has_errors) {
    out << "\nexecution errors at " << fmt(r.error_rate, "%.2f") << " of the steps:\n";
    for (ErrorKind k : kErrorKinds) {
      const ErrorKindResult& e = r.errors[static_cast<std::size_t>(k)];
      char row[300];
      std::snprintf(row, sizeof row, "  %-10s auroc %s precision %s recall %s f1 %s (%zu errors in %zu steps)\n",
                    to_string(k), fmt(e.auroc).c_str(), fmt(e.precision).c_str(), fmt(e.recall).c_str(),
                    fmt(e.f1).c_str(), e.errors, e.steps);
      out << row;
    }
  }
}

std::vector<std::string> write_plots(const std::string& dir, const EvalResult& r, const std::string& title) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw corpus::OutputError(dir + ": cannot create directory: " + ec.message());
  std::vector<std::string> written;
  std::string error;
  {
    tools::LineChart chart;
    chart.title = title + ": task accuracy against steps observed";
    chart.x_label = "steps observed";
    chart.y_label = "task accuracy (most probable task is the true one)";
    std::size_t last = 1;
    for (const ModelResult& mr : r.models) {
      tools::PlotSeries s;
      s.name = mr.model;
      for (std::size_t t = 0; t < kCurveSteps; ++t) {
        // Only points backed by at least 10 sequences: the tail of a few long ones says little.
        if (mr.metrics.curve_count[t] < 10) continue;
        s.x.push_back(static_cast<double>(t + 1));
        s.y.push_back(mr.metrics.curve(t));
        last = std::max(last, t + 1);
      }
      s.markers = s.x.size() <= 40;  // a long curve reads better as a line
      chart.series.push_back(std::move(s));
    }
    chart.x_min = 1;
    chart.x_max = static_cast<double>(last);
    chart.x_tick = last > 100 ? 20 : last > 40 ? 10 : last > 12 ? 2 : 1;
    const std::string p = (fs::path(dir) / "task_accuracy_vs_steps.png").string();
    if (!tools::write_png(p, tools::draw(chart), error)) throw corpus::OutputError(error);
    written.push_back(p);
  }
  if (!r.noise.empty()) {
    tools::LineChart chart;
    chart.title = title + ": accuracy against observation noise";
    chart.x_label = "noise rate R (each observed action and object replaced with probability R)";
    chart.y_label = "accuracy";
    chart.x_min = 0;
    chart.x_max = r.noise.back().rate > 0 ? r.noise.back().rate : 1;
    chart.x_tick = 0.1;
    for (std::size_t k = 0; k < r.noise.front().models.size(); ++k) {
      tools::PlotSeries task, next;
      task.name = r.noise.front().models[k].model + " task (final)";
      next.name = r.noise.front().models[k].model + " next_top1";
      for (const NoiseResult& n : r.noise) {
        task.x.push_back(n.rate);
        task.y.push_back(n.models[k].metrics.accuracy_final());
        next.x.push_back(n.rate);
        next.y.push_back(n.models[k].metrics.next_top1());
      }
      chart.series.push_back(std::move(task));
      chart.series.push_back(std::move(next));
    }
    const std::string p = (fs::path(dir) / "noise.png").string();
    if (!tools::write_png(p, tools::draw(chart), error)) throw corpus::OutputError(error);
    written.push_back(p);
  }
  return written;
}

}  // namespace taskrec::eval

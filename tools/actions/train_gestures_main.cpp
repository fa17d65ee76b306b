// taskrec-train-gestures --msrc12 DIR [--protocol leave-one-subject-out|cross-performer|leave-one-out] [--json]
//                        [--states N] [--before F] [--after F] [--save FILE]
// taskrec-train-gestures --msrc12 DIR --evaluate FILE [--json]
// taskrec-train-gestures --sim [--users N] [--train-users K] [--repetitions R] [--seed S] [--window W]
//                        [--spotting] [--out config/gestures.yaml] [--json]
// Trains one left-to-right HMM per gesture (k-means initialisation, Baum-Welch) and prints the held-out
// accuracy and confusion matrix. Exit status 2: a bad option or a malformed data file (the message names the
// file and line).
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>
#include <type_traits>

#include <fstream>

#include "firmware_like/events/json_writer.hpp"
#include "hal/ground_truth.hpp"
#include "tools/actions/msrc12_cli.hpp"
#include "tools/actions/scenario_spotting.hpp"
#include "tools/actions/sim_gesture_eval.hpp"
#include "hal/common/excerpt.hpp"
#include "tools/common/cli_args.hpp"

namespace {

const char* kUsage =
    "usage: taskrec-train-gestures --msrc12 DIR [--protocol P] [--json] [--save FILE]\n"
    "  P = leave-one-subject-out (default): each subject tested by models trained on the others, the settings\n"
    "      of each fold chosen from a grid by leave-one-training-subject-out on its training subjects only;\n"
    "      cross-performer: the same folds with fixed settings (8 states, floor 0.05 unless given);\n"
    "      leave-one-out: each instance tested by models trained on all the others (fixed settings)\n"
    "  --states N / --mixtures M / --variance-floor V / --smoothing F fix that setting (also in the grid)\n"
    "  --grid-states L, --grid-mixtures L, --grid-floor L, --grid-smoothing L: the grid's values, comma lists\n"
    "      (default 8,12,16; 1,2; 0.1,0.2,0.3,0.5; 1)\n"
    "  --relative-floor / --absolute-floor: the floor per feature spread (the grid's default) or in the\n"
    "      features' units (the fixed protocols' default)\n"
    "  --before/--after frames kept before/after each tagged action point (default 30/30)\n"
    "  --normalise-subject  each subject's features standardised by its own statistics (transductive; the\n"
    "                   runtime does not do it, so not with --save or --evaluate)\n"
    "  --save FILE      write models trained on every subject of DIR (settings chosen by leave-one-subject-\n"
    "                   out over them) in config/gestures.yaml's format; runs the protocol only if --protocol\n"
    "usage: taskrec-train-gestures --msrc12 DIR --evaluate FILE [--json]\n"
    "  scores a saved model file on DIR's instances: {\"accuracy\": ..., \"instances\": ...}\n"
    "  --states N       states per gesture HMM (sim default 8, at most 16)\n"
    "  --mixtures M     Gaussian components per state (at most 4; also with --sim)\n"
    "  --variance-floor V  smallest emission variance\n"
"usage: taskrec-train-gestures --sim [--users N] [--train-users K] [--repetitions R] [--seed S]\n"
    "                              [--window W] [--states N] [--spotting] [--out FILE] [--json]\n"
    "  simulated users (tools/actions/sim_users.hpp): the first K of N train (default 5 of 8), the others\n"
    "  are held out; R repetitions of each of the eight gestures (default 10); --spotting also spots the\n"
    "  gestures in continuous streams of the held-out users with a W-frame window (default 45); --out writes\n"
    "  the models and their calibration (config/gestures.yaml's format)\n"
    "  --smoothing F      frames of the joints' moving average (sim default 5, MSRC-12 1; at most 8)\n"
    "  --rest-states N    states of the rest model (default 4)      --min-frames F  shortest event (8)\n"
    "  --noise M          joint noise per coordinate, m (0.012)     --dropout P     per joint and frame (0.004)\n"
    "  --iterations N     Baum-Welch iterations at most (30)\n"
    "  --train-clean 0|1  each training user also performs noise-free (1)\n"
    "  (--sim trains on standardised features with --variance-floor 0.1 of each spread and 4 mixtures by default)\n"
    "usage: taskrec-train-gestures --scenario FILE [--scenario FILE...] [--gestures config/gestures.yaml] [--json]\n"
    "  the models of a gesture file on scenario scripts performed by the simulator's default person:\n"
    "  spotting (precision, recall, F1) and each script step classified whole\n";

// The spotting counts as JSON members.
void write_spot_counts(taskrec::events::JsonWriter& w, const taskrec::tools::SpotCounts& c) {
  const std::pair<const char*, std::size_t> counts[] = {{"true_gestures", c.true_gestures}, {"detections", c.detections},
                                                        {"matched", c.matched}, {"repeated", c.duplicates},
                                                        {"wrong_label", c.wrong_label}, {"on_rest", c.false_alarms}};
  for (const auto& [key, n] : counts) {
    w.key(key);
    w.integer(static_cast<long long>(n));
  }
  const std::pair<const char*, double> rates[] = {{"precision", c.precision()}, {"recall", c.recall()}, {"f1", c.f1()}};
  for (const auto& [key, v] : rates) {
    w.key(key);
    w.number(v);
  }
}

int run_scenarios(const std::vector<std::string>& paths, const std::string& gestures, bool json) {
  taskrec::io::GestureConfig config;
  std::string error;
  if (!taskrec::io::load_gesture_config(gestures, config, error)) {
    std::cerr << "taskrec-train-gestures: " << error << "\n";
    return 2;
  }
  std::vector<taskrec::tools::ScenarioSpotting> r;
  try {
    r = taskrec::tools::evaluate_scenarios(config, paths);
  } catch (const std::exception& e) {
    std::cerr << "taskrec-train-gestures: " << e.what() << "\n";
    return 2;
  }
  taskrec::tools::SpotCounts all;
  taskrec::tools::RateCount steps;
  for (const auto& s : r) {
    all.true_gestures += s.spotting.true_gestures;
    all.detections += s.spotting.detections;
    all.matched += s.spotting.matched;
    all.duplicates += s.spotting.duplicates;
    all.wrong_label += s.spotting.wrong_label;
    all.false_alarms += s.spotting.false_alarms;
    steps.hits += s.segmented.hits;
    steps.total += s.segmented.total;
  }
  if (json) {
    std::vector<char> buffer(1 << 14);
    taskrec::events::JsonWriter w(buffer.data(), buffer.size());
    w.begin_object();
    w.key("protocol");
    w.string("scenarios");
    w.key("gestures_file");
    w.string(gestures);
    w.key("scenarios");
    w.integer(static_cast<long long>(r.size()));
    write_spot_counts(w, all);
    w.key("steps");
    w.integer(static_cast<long long>(steps.total));
    w.key("steps_classified");
    w.number(steps.rate());
    w.end_object();
    std::cout << w.view() << "\n";
    return 0;
  }
  for (const auto& s : r) {
    std::cout << s.path << ": " << s.spotting.matched << " of " << s.spotting.true_gestures << " gestures found, "
              << s.spotting.detections << " events; " << s.segmented.hits << " of " << s.segmented.total
              << " steps classified\n";
  }
  std::cout << "all: precision " << all.precision() << ", recall " << all.recall() << ", F1 " << all.f1() << " ("
            << all.duplicates << " repeated, " << all.wrong_label << " wrong label, " << all.false_alarms
            << " on rest); steps classified " << steps.hits << " of " << steps.total << "\n";
  return 0;
}

int run_sim(const taskrec::tools::SimEvalOptions& o, bool json, const std::string& out_path, int argc, char** argv) {
  taskrec::tools::SimEvalResult r;
  try {
    r = taskrec::tools::evaluate_sim(o);
  } catch (const std::exception& e) {
    std::cerr << "taskrec-train-gestures: " << e.what() << "\n";
    return 2;
  }
  if (!out_path.empty()) {
    std::string comment =
        "Gesture HMMs of the paper's eight gestures (docs/actions.md), written by taskrec-train-gestures:\n ";
    comment.append(" taskrec-train-gestures");
    for (int k = 1; k < argc; ++k) comment.append(" ").append(argv[k]);
    comment.append("\nTrained on " + std::to_string(r.train_users) + " simulated users (" +
                   std::to_string(r.train_instances) + " repetitions), " + std::to_string(r.users - r.train_users) +
                   " held out: segmented accuracy " + std::to_string(r.segmented.hits) + "/" +
                   std::to_string(r.segmented.total) + (r.spotting.true_gestures ? ", spotting F1 " +
                   std::to_string(r.spotting.f1()).substr(0, 5) : std::string()) + ".\n"
                   "Read at init by firmware_like/io/gesture_config.hpp (the format is documented there):\n"
                   "left-to-right models, start in state 0; stay = self-transitions; mean, variance per state\n"
                   "(per state and Gaussian component, with `weight` per state, where mixtures > 1)\n"
                   "over the " + std::to_string(taskrec::actions::kMotionFeatures) + " invariant features of algo/actions/features.hpp.");
    std::ofstream f(out_path);
    f << taskrec::io::gesture_config_to_yaml(r.config, comment);
    if (!f) {
      std::cerr << "taskrec-train-gestures: cannot write " << out_path << "\n";
      return taskrec::tools::kExitOutputFailed;
    }
  }
  if (json) {
    std::vector<char> buffer(1 << 16);
    taskrec::events::JsonWriter w(buffer.data(), buffer.size());
    w.begin_object();
    w.key("protocol");
    w.string("sim");
    w.key("users");
    w.integer(static_cast<long long>(r.users));
    w.key("train_users");
    w.integer(static_cast<long long>(r.train_users));
    w.key("repetitions");
    w.integer(static_cast<long long>(r.repetitions));
    w.key("instances");
    w.integer(static_cast<long long>(r.segmented.total));
    w.key("accuracy");
    w.number(r.segmented.rate());
    w.key("gestures");
    w.begin_array();
    for (const char* n : taskrec::hal::kGestureNames) w.string(n);
    w.end_array();
    taskrec::tools::write_confusion(w, r.confusion);
    w.key("threshold_bias");
    w.number(r.threshold_bias);
    w.key("gestures_pass");
    w.number(r.gestures_pass.rate());
    w.key("non_gestures_rejected");
    w.number(r.non_gestures_rejected.rate());
    w.key("gestures_pass_unbiased");
    w.number(r.gestures_pass_raw.rate());
    w.key("non_gestures_rejected_unbiased");
    w.number(r.non_gestures_rejected_raw.rate());
    w.key("non_gestures");
    w.integer(static_cast<long long>(r.non_gestures_rejected.total));
    w.key("temperature");
    w.number(r.temperature);
    w.key("nll");
    w.number(r.nll);
    w.key("ece");
    w.number(r.ece);
    w.key("nll_exact");
    w.number(r.nll_exact);
    w.key("ece_exact");
    w.number(r.ece_exact);
    if (o.spotting) {
      w.key("spotting");
      w.begin_object();
      const auto& c = r.spotting;
      w.key("filler_bias");
      w.number(r.spot_bias);
      w.key("entry_penalty");
      w.number(r.spot_penalty);
      w.key("train_f1");
      w.number(r.spot_train_f1);
      write_spot_counts(w, c);
      w.key("frames_window_top1");
      w.number(r.window_frames.rate());
      w.key("frames_window_p_true");
      w.number(r.window_p_true);
      w.key("frames_network_top1");
      w.number(r.network_frames.rate());
      w.key("frames_network_p_true");
      w.number(r.network_p_true);
      w.key("mean_start_offset");
      w.number(c.mean_start_offset());
      w.key("mean_end_offset");
      w.number(c.mean_end_offset());
      w.key("frames");
      w.integer(static_cast<long long>(r.stream_frames));
      w.end_object();
    }
    w.end_object();
    if (w.overflowed()) {
      std::cerr << "taskrec-train-gestures: the JSON result overflowed its buffer\n";
      return 1;
    }
    std::cout << w.view() << "\n";
    return 0;
  }
  std::cout << "sim: " << r.train_users << " training users (" << r.train_instances << " repetitions), "
            << r.users - r.train_users << " held out: " << r.segmented.hits << " of " << r.segmented.total
            << " segmented repetitions (" << 100.0 * r.segmented.rate() << " %)\nconfusion (rows true, columns predicted):\n";
  for (std::size_t t = 0; t < r.confusion.size(); ++t) {
    std::cout << taskrec::hal::kGestureNames[t];
    for (std::size_t k = std::string(taskrec::hal::kGestureNames[t]).size(); k < 8; ++k) std::cout << ' ';
    for (int c : r.confusion[t]) std::cout << " " << (c < 10 ? " " : "") << c;
    std::cout << "\n";
  }
  std::cout << "threshold model: bias " << r.threshold_bias << " nats/frame; held out, " << r.gestures_pass.hits << "/"
            << r.gestures_pass.total << " gestures pass (" << r.gestures_pass_raw.hits << " unbiased), "
            << r.non_gestures_rejected.hits << "/" << r.non_gestures_rejected.total << " non-gestures rejected ("
            << r.non_gestures_rejected_raw.hits << " unbiased)\n";
  std::cout << "soft evidence: temperature " << r.temperature << " nats/frame: NLL " << r.nll << ", ECE " << r.ece
            << " (exact posterior: NLL " << r.nll_exact << ", ECE " << r.ece_exact << ")\n";
  if (o.spotting) {
    const auto& c = r.spotting;
    std::cout << "spotting: filler bias " << r.spot_bias << " nats/frame, entry penalty " << r.spot_penalty
              << " nats (F1 " << r.spot_train_f1
              << " on the training users' streams); held out, " << c.matched << " of " << c.true_gestures
              << " gestures found, " << c.detections << " detections: precision " << c.precision() << ", recall "
              << c.recall() << ", F1 " << c.f1() << " (unmatched: " << c.duplicates << " repeated, " << c.wrong_label
              << " wrong label, " << c.false_alarms << " on rest); start " << c.mean_start_offset() << ", end "
              << c.mean_end_offset() << " frames from the truth\n";
    std::cout << "per frame of the streams: top gesture = truth in " << 100.0 * r.window_frames.rate()
              << " % of frames for the window's n-best (mean p of the truth " << r.window_p_true << "), "
              << 100.0 * r.network_frames.rate() << " % for the network's (" << r.network_p_true << ")\n";
  }
  return 0;
}

std::size_t parse_count(const std::string& option, const char* text) {
  return taskrec::tools::count_option(option, text, 0, 100000, "a whole number in [0, 100000]");
}

// A comma list of the grid: whole numbers in [lo, hi], or (real) positive variances.
template <class T>
std::vector<T> parse_list(const std::string& option, const std::string& text, std::size_t lo, std::size_t hi) {
  std::vector<T> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = text.find(',', from);
    const std::string item = text.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    if constexpr (std::is_floating_point_v<T>) {
      out.push_back(taskrec::tools::real_option(option, item, 1e-9, 1e6, "a list of variances in [1e-9, 1e6]"));
    } else {
      out.push_back(static_cast<T>(taskrec::tools::count_option(option, item, lo, hi, "a list of whole numbers in range")));
    }
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  bool sim = false;
  std::string out_path;
  std::vector<std::string> scenarios;
  std::string gestures_file = "config/gestures.yaml";
  taskrec::tools::Msrc12CliOptions mo;
  taskrec::tools::GestureEvalOptions& o = mo.eval;
  taskrec::tools::SimEvalOptions so;
  so.spotting = false;
  bool states_given = false;
  bool floor_given = false;
  bool protocol_given = false;
  const std::size_t max_states = taskrec::capacity::kMaxHmmStates;
  const std::size_t max_mixtures = taskrec::capacity::kMaxMixtures;
  const std::size_t max_smoothing = taskrec::capacity::kMaxSmoothingFrames;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      const bool has_value = k + 1 < argc;
      if (a == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--json") {
        json = true;
      } else if (a == "--scenario" && has_value) {
        scenarios.push_back(argv[++k]);
      } else if (a == "--gestures" && has_value) {
        gestures_file = argv[++k];
      } else if (a == "--relative-floor") {
        o.relative_floor = o.grid.relative_floor = true;
      } else if (a == "--normalise-subject") {
        o.normalise_per_subject = true;
      } else if (a == "--absolute-floor") {
        o.relative_floor = o.grid.relative_floor = false;
      } else if (a == "--sim") {
        sim = true;
      } else if (a == "--spotting") {
        so.spotting = true;
      } else if (a == "--users" && has_value) {
        so.users = parse_count(a, argv[++k]);
      } else if (a == "--train-users" && has_value) {
        so.train_users = parse_count(a, argv[++k]);
      } else if (a == "--repetitions" && has_value) {
        so.repetitions = parse_count(a, argv[++k]);
      } else if (a == "--seed" && has_value) {
        so.seed = parse_count(a, argv[++k]);
      } else if (a == "--window" && has_value) {
        so.runtime.window = parse_count(a, argv[++k]);
      } else if (a == "--min-frames" && has_value) {
        so.runtime.spotter.min_frames = parse_count(a, argv[++k]);
      } else if (a == "--iterations" && has_value) {
        so.training.max_iterations = o.training.max_iterations = parse_count(a, argv[++k]);
      } else if (a == "--rest-states" && has_value) {
        so.rest_states = parse_count(a, argv[++k]);
      } else if (a == "--smoothing" && has_value) {
        so.runtime.smoothing = o.smoothing = taskrec::tools::count_option(
            a, argv[++k], 1, max_smoothing, "frames of the moving average in [1, 8]");
        o.grid.smoothing = {o.smoothing};
      } else if (a == "--noise" && has_value) {
        so.noise_sigma_m = static_cast<float>(taskrec::tools::real_option(a, argv[++k], 0, 0.5, "metres of joint noise in [0, 0.5]"));
      } else if (a == "--train-clean" && has_value) {
        so.train_clean = parse_count(a, argv[++k]) != 0;
      } else if (a == "--dropout" && has_value) {
        so.dropout_per_frame = static_cast<float>(taskrec::tools::real_option(a, argv[++k], 0, 1, "a probability in [0, 1]"));
      } else if (a == "--out" && has_value) {
        out_path = argv[++k];
      } else if (a == "--msrc12" && has_value) {
        mo.dir = argv[++k];
      } else if (a == "--save" && has_value) {
        mo.save_path = argv[++k];
      } else if (a == "--evaluate" && has_value) {
        mo.evaluate_path = argv[++k];
      } else if (a == "--protocol" && has_value) {
        o.protocol = argv[++k];
        protocol_given = true;
      } else if (a == "--mixtures" && has_value) {
        so.training.mixtures = o.training.mixtures =
            taskrec::tools::count_option(a, argv[++k], 1, max_mixtures, "Gaussians per state in [1, 4]");
        o.grid.mixtures = {o.training.mixtures};
      } else if (a == "--states" && has_value) {
        o.training.states = taskrec::tools::count_option(a, argv[++k], 1, max_states, "states in [1, 16]");
        o.grid.states = {o.training.states};
        states_given = true;
      } else if (a == "--variance-floor" && has_value) {
        o.training.variance_floor = taskrec::tools::real_option(a, argv[++k], 1e-9, 1e6, "a positive variance in [1e-9, 1e6]");
        o.grid.variance_floor = {o.training.variance_floor};
        floor_given = true;
      } else if (a == "--grid-states" && has_value) {
        o.grid.states = parse_list<std::size_t>(a, argv[++k], 1, max_states);
      } else if (a == "--grid-mixtures" && has_value) {
        o.grid.mixtures = parse_list<std::size_t>(a, argv[++k], 1, max_mixtures);
      } else if (a == "--grid-floor" && has_value) {
        o.grid.variance_floor = parse_list<double>(a, argv[++k], 0, 0);
      } else if (a == "--grid-smoothing" && has_value) {
        o.grid.smoothing = parse_list<std::size_t>(a, argv[++k], 1, max_smoothing);
      } else if (a == "--before" && has_value) {
        o.before = parse_count(a, argv[++k]);
      } else if (a == "--after" && has_value) {
        o.after = parse_count(a, argv[++k]);
      } else {
        throw std::invalid_argument(std::string("unknown option or missing value `").append(taskrec::hal::excerpt(a)).append("`"));
      }
    }
    if (!scenarios.empty()) {
      if (sim || !mo.dir.empty()) throw std::invalid_argument("--scenario excludes --sim and --msrc12");
    } else if (sim) {
      if (!mo.dir.empty()) throw std::invalid_argument("--sim and --msrc12 exclude each other");
      if (states_given) so.training.states = o.training.states;
      if (floor_given) so.training.variance_floor = o.training.variance_floor;
      if (so.runtime.window < 1 || so.runtime.window > taskrec::capacity::kMaxWindowFrames) {
        throw std::invalid_argument("--window must be in 1..120");
      }
      if (so.users > 64 || so.repetitions > 50) throw std::invalid_argument("--users is at most 64, --repetitions 50");
    } else if (mo.dir.empty()) {
      throw std::invalid_argument("--msrc12 DIR, --sim or --scenario FILE is required");
    }
    if (o.protocol != "leave-one-subject-out" && o.protocol != "cross-performer" && o.protocol != "leave-one-out") {
      throw std::invalid_argument(std::string("unknown protocol `").append(taskrec::hal::excerpt(o.protocol)).append("`"));
    }
    if (!mo.evaluate_path.empty() && (!mo.save_path.empty() || protocol_given)) {
      throw std::invalid_argument("--evaluate excludes --save and --protocol");
    }
    if (o.normalise_per_subject && (!mo.evaluate_path.empty() || !mo.save_path.empty())) {
      throw std::invalid_argument("--normalise-subject excludes --save and --evaluate (a model file cannot say "
                                  "that its features are normalised)");
    }
    if ((!mo.evaluate_path.empty() || !mo.save_path.empty()) && mo.dir.empty()) {
      throw std::invalid_argument("--save and --evaluate need --msrc12 DIR");
    }
  } catch (const std::exception& e) {
    std::cerr << "taskrec-train-gestures: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (!scenarios.empty()) return run_scenarios(scenarios, gestures_file, json);
  if (sim) return run_sim(so, json, out_path, argc, argv);
  mo.json = json;
  mo.run_protocol = mo.save_path.empty() || protocol_given;
  mo.command_line = "taskrec-train-gestures";
  for (int k = 1; k < argc; ++k) mo.command_line.append(" ").append(argv[k]);
  return taskrec::tools::msrc12_main(mo, std::cout, std::cerr);
}

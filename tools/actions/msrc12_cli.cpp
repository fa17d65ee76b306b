#include "tools/actions/msrc12_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <utility>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "firmware_like/events/json_writer.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "tools/common/cli_args.hpp"

namespace taskrec::tools {
namespace {

std::string gesture_name(int g) { return std::string("G").append(std::to_string(g)); }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The MSRC-12 gesture id of a model name G1..G12; 0 for any other name.
int gesture_id(const std::string& name) {
  for (int g = 1; g <= 12; ++g) {
    if (name == gesture_name(g)) return g;
  }
  return 0;
}

// Whole-number members of a JSON object, in order.
void write_counts(events::JsonWriter& w, std::initializer_list<std::pair<const char*, std::size_t>> members) {
  for (const auto& [key, n] : members) {
    w.key(key);
    w.integer(static_cast<long long>(n));
  }
}

void write_settings(events::JsonWriter& w, const GestureSettings& s) {
  w.key("settings");
  w.begin_object();
  write_counts(w, {{"states", s.states}, {"mixtures", s.mixtures}});
  w.key("variance_floor");
  w.number(s.variance_floor);
  w.key("relative_floor");
  w.boolean(s.relative_floor);
  write_counts(w, {{"smoothing", s.smoothing}});
  w.end_object();
}

std::string settings_text(const GestureSettings& s) {
  return std::to_string(s.states) + " states, " + std::to_string(s.mixtures) + " Gaussian(s), variance floor " +
         number_text(s.variance_floor) + (s.relative_floor ? " of each feature's spread" : "") + ", smoothing " +
         std::to_string(s.smoothing);
}

std::string subjects_text(const std::vector<int>& subjects) {
  std::string s;
  for (int p : subjects) s.append(s.empty() ? "" : ", ").append(std::to_string(p));
  return s;
}

int print_json(events::JsonWriter& w, std::ostream& out, std::ostream& err) {
  if (w.overflowed()) {
    err << "taskrec-train-gestures: the JSON result overflowed its buffer\n";
    return kExitOutputFailed;
  }
  out << w.view() << "\n";
  return 0;
}

void print_confusion(const GestureEvalResult& r, std::ostream& out) {
  out << "confusion (rows true, columns predicted):\n";
  for (std::size_t t = 0; t < r.confusion.size(); ++t) {
    out << "G" << r.gestures[t] << (r.gestures[t] < 10 ? " " : "");
    for (int c : r.confusion[t]) out << " " << (c < 10 ? " " : "") << c;
    out << "\n";
  }
}

int print_protocol(const GestureEvalResult& r, bool json, std::ostream& out, std::ostream& err) {
  if (json) {
    std::vector<char> buffer(1 << 16);
    events::JsonWriter w(buffer.data(), buffer.size());
    w.begin_object();
    w.key("protocol");
    w.string(r.protocol);
    w.key("accuracy");
    w.number(r.accuracy());
    write_counts(w, {{"instances", r.instances}, {"unclassified", r.unclassified}, {"rejected_by_threshold", r.rejected}});
    if (!r.folds.empty()) {
      write_counts(w, {{"candidates", r.candidates}});
      w.key("folds");
      w.begin_array();
      for (const FoldReport& f : r.folds) {
        w.begin_object();
        w.key("test_subject");
        w.integer(f.subject);
        w.key("train_subjects");
        w.begin_array();
        for (int p : f.train) w.integer(p);
        w.end_array();
        write_counts(w, {{"instances", f.instances}, {"correct", f.correct}});
        w.key("accuracy");
        w.number(f.accuracy());
        write_settings(w, f.settings);
        if (f.inner_accuracy >= 0) {
          w.key("inner_accuracy");
          w.number(f.inner_accuracy);
        }
        w.end_object();
      }
      w.end_array();
    }
    w.key("gestures");
    w.begin_array();
    for (int g : r.gestures) w.string(gesture_name(g));
    w.end_array();
    write_confusion(w, r.confusion);
    w.end_object();
    return print_json(w, out, err);
  }
  out << "protocol " << r.protocol << ": " << r.correct << " of " << r.instances << " instances ("
      << 100.0 * r.accuracy() << " %), " << r.unclassified << " unclassified, " << r.rejected
      << " rejected by the threshold model\n";
  for (const FoldReport& f : r.folds) {
    out << "test subject " << f.subject << " (trained on " << subjects_text(f.train) << "): " << f.correct << " of "
        << f.instances << " (" << 100.0 * f.accuracy() << " %); " << settings_text(f.settings);
    if (f.inner_accuracy >= 0) {
      out << ", chosen of " << r.candidates << " by the inner split (accuracy " << f.inner_accuracy << ")";
    }
    out << "\n";
  }
  print_confusion(r, out);
  return 0;
}

int save_models(const Msrc12CliOptions& o, const std::vector<Msrc12Sequence>& sequences, std::ostream& out,
                std::ostream& err) {
  const Msrc12Models m = train_msrc12_models(sequences, o.eval);
  io::GestureConfig c;
  for (std::size_t k = 0; k < m.gestures.size(); ++k) c.names.push_back(gesture_name(m.gestures[k]));
  c.models = m.models;
  c.options.smoothing = m.settings.smoothing;
  c.options.window = std::min(o.eval.before + o.eval.after + 1, capacity::kMaxWindowFrames);
  const std::string comment =
      "MSRC-12 gesture HMMs (docs/actions.md), written by taskrec-train-gestures:\n " + o.command_line +
      "\nTrained on subjects " + subjects_text(m.subjects) + " (" + std::to_string(m.instances) +
      " instances); " + settings_text(m.settings) + ",\nchosen of " + std::to_string(m.candidates) +
      " by leave-one-subject-out over those subjects (accuracy " + number_text(m.inner_accuracy) +
      ").\nThe threshold model is not calibrated (MSRC-12 has no non-gesture recordings).";
  std::ofstream f(o.save_path);
  f << io::gesture_config_to_yaml(c, comment);
  f.close();
  if (!f) {
    err << "taskrec-train-gestures: cannot write " << o.save_path << "\n";
    return kExitOutputFailed;
  }
  if (o.json) {
    std::vector<char> buffer(1 << 12);
    events::JsonWriter w(buffer.data(), buffer.size());
    w.begin_object();
    w.key("saved");
    w.string(o.save_path);
    write_counts(w, {{"instances", m.instances}, {"candidates", m.candidates}});
    w.key("subjects");
    w.begin_array();
    for (int p : m.subjects) w.integer(p);
    w.end_array();
    write_settings(w, m.settings);
    w.key("inner_accuracy");
    w.number(m.inner_accuracy);
    w.end_object();
    return print_json(w, out, err);
  }
  out << "saved " << o.save_path << ": " << m.gestures.size() << " models trained on subjects "
      << subjects_text(m.subjects) << " (" << m.instances << " instances); " << settings_text(m.settings)
      << ", chosen of " << m.candidates << " by leave-one-subject-out over them (accuracy " << m.inner_accuracy
      << ")\n";
  return 0;
}

int evaluate_saved(const Msrc12CliOptions& o, const std::vector<Msrc12Sequence>& sequences, std::ostream& out,
                   std::ostream& err) {
  io::GestureConfig c;
  std::string error;
  if (!io::load_gesture_config(o.evaluate_path, c, error)) {
    err << "taskrec-train-gestures: " << error << "\n";
    return 2;
  }
  std::vector<int> gestures;
  for (const std::string& name : c.names) {
    const int g = gesture_id(name);
    if (g == 0) {
      err << "taskrec-train-gestures: " << o.evaluate_path << ": gestures.models: `" << name
          << "` is not an MSRC-12 gesture (G1..G12)\n";
      return 2;
    }
    gestures.push_back(g);
  }
  GestureEvalResult r;
  try {
    r = score_msrc12(gestures, c.models, c.options.smoothing, sequences, o.eval.before, o.eval.after);
  } catch (const std::exception& e) {
    err << "taskrec-train-gestures: " << o.evaluate_path << ": gestures.models: " << e.what() << " (data in "
        << o.dir << ")\n";
    return 2;
  }
  if (o.json) {
    std::vector<char> buffer(1 << 12);
    events::JsonWriter w(buffer.data(), buffer.size());
    w.begin_object();
    w.key("accuracy");
    w.number(r.accuracy());
    write_counts(w, {{"instances", r.instances}, {"correct", r.correct}, {"unclassified", r.unclassified}});
    w.key("models");
    w.string(o.evaluate_path);
    w.end_object();
    return print_json(w, out, err);
  }
  out << o.evaluate_path << " on " << o.dir << ": " << r.correct << " of " << r.instances << " instances ("
      << 100.0 * r.accuracy() << " %), " << r.unclassified << " unclassified\n";
  print_confusion(r, out);
  return 0;
}

}  // namespace

void write_confusion(events::JsonWriter& w, const std::vector<std::vector<int>>& confusion) {
  w.key("confusion");
  w.begin_array();
  for (const auto& row : confusion) {
    w.begin_array();
    for (int c : row) w.integer(c);
    w.end_array();
  }
  w.end_array();
}

int msrc12_main(const Msrc12CliOptions& o, std::ostream& out, std::ostream& err) {
  try {
    const std::vector<Msrc12Sequence> sequences = read_msrc12_folder(o.dir);
    if (!o.evaluate_path.empty()) return evaluate_saved(o, sequences, out, err);
    if (!o.save_path.empty()) {
      if (const int s = save_models(o, sequences, out, err); s != 0 || !o.run_protocol) return s;
    }
    return print_protocol(evaluate_msrc12(sequences, o.eval), o.json, out, err);
  } catch (const std::exception& e) {
    err << "taskrec-train-gestures: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace taskrec::tools

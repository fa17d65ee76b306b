// taskrec-train-gestures --msrc12 DIR --protocol cross-performer|leave-one-out [--json] [--states N]
//                        [--before F] [--after F]
// Trains one left-to-right HMM per gesture (k-means initialisation, Baum-Welch) and prints the held-out
// accuracy and confusion matrix. Exit status 2: a bad option or a malformed data file (the message names the
// file and line).
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware_like/events/json_writer.hpp"
#include "tools/actions/gesture_eval.hpp"

namespace {

const char* kUsage =
    "usage: taskrec-train-gestures --msrc12 DIR --protocol cross-performer|leave-one-out [--json]\n"
    "                              [--states N] [--before FRAMES] [--after FRAMES] [--variance-floor V]\n"
    "  --states N       states per gesture HMM (default 8, at most 16)\n"
    "  --before/--after frames kept before/after each tagged action point (default 30/30)\n"
    "  --variance-floor V  smallest emission variance (default 0.05)\n";

std::size_t parse_count(const std::string& option, const char* text) {
  char* e = nullptr;
  const long v = std::strtol(text, &e, 10);
  if (e == text || *e != '\0' || v < 0 || v > 100000) {
    throw std::invalid_argument(std::string(option).append(" expects a non-negative integer, got `").append(text).append("`"));
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  bool json = false;
  taskrec::tools::GestureEvalOptions o;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      const bool has_value = k + 1 < argc;
      if (a == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--json") {
        json = true;
      } else if (a == "--msrc12" && has_value) {
        dir = argv[++k];
      } else if (a == "--protocol" && has_value) {
        o.protocol = argv[++k];
      } else if (a == "--states" && has_value) {
        o.training.states = parse_count(a, argv[++k]);
      } else if (a == "--variance-floor" && has_value) {
        char* e = nullptr;
        o.training.variance_floor = std::strtod(argv[++k], &e);
        if (*e != '\0' || !(o.training.variance_floor > 0)) throw std::invalid_argument("--variance-floor expects a positive number");
      } else if (a == "--before" && has_value) {
        o.before = parse_count(a, argv[++k]);
      } else if (a == "--after" && has_value) {
        o.after = parse_count(a, argv[++k]);
      } else {
        throw std::invalid_argument(std::string("unknown option or missing value `").append(a).append("`"));
      }
    }
    if (dir.empty()) throw std::invalid_argument("--msrc12 DIR is required");
    if (o.protocol != "cross-performer" && o.protocol != "leave-one-out") {
      throw std::invalid_argument(std::string("unknown protocol `").append(o.protocol).append("`"));
    }
    if (o.training.states < 1 || o.training.states > taskrec::capacity::kMaxHmmStates) {
      throw std::invalid_argument("--states must be in 1..16");
    }
  } catch (const std::exception& e) {
    std::cerr << "taskrec-train-gestures: " << e.what() << "\n" << kUsage;
    return 2;
  }
  taskrec::tools::GestureEvalResult r;
  try {
    const auto sequences = taskrec::tools::read_msrc12_folder(dir);
    r = taskrec::tools::evaluate_msrc12(sequences, o);
  } catch (const std::exception& e) {
    std::cerr << "taskrec-train-gestures: " << e.what() << "\n";
    return 2;
  }
  if (json) {
    std::vector<char> buffer(1 << 16);
    taskrec::events::JsonWriter w(buffer.data(), buffer.size());
    w.begin_object();
    w.key("protocol");
    w.string(r.protocol);
    w.key("instances");
    w.integer(static_cast<long long>(r.instances));
    w.key("accuracy");
    w.number(r.accuracy());
    w.key("unclassified");
    w.integer(static_cast<long long>(r.unclassified));
    w.key("rejected_by_threshold");
    w.integer(static_cast<long long>(r.rejected));
    w.key("gestures");
    w.begin_array();
    for (int g : r.gestures) w.string(std::string("G").append(std::to_string(g)));
    w.end_array();
    w.key("confusion");
    w.begin_array();
    for (const auto& row : r.confusion) {
      w.begin_array();
      for (int c : row) w.integer(c);
      w.end_array();
    }
    w.end_array();
    w.end_object();
    if (w.overflowed()) {
      std::cerr << "taskrec-train-gestures: the JSON result overflowed its buffer\n";
      return 1;
    }
    std::cout << w.view() << "\n";
  } else {
    std::cout << "protocol " << r.protocol << ": " << r.correct << " of " << r.instances << " instances ("
              << 100.0 * r.accuracy() << " %), " << r.unclassified << " unclassified, " << r.rejected
              << " rejected by the threshold model\nconfusion (rows true, columns predicted):\n";
    for (std::size_t t = 0; t < r.confusion.size(); ++t) {
      std::cout << "G" << r.gestures[t] << (r.gestures[t] < 10 ? " " : "");
      for (int c : r.confusion[t]) std::cout << " " << (c < 10 ? " " : "") << c;
      std::cout << "\n";
    }
  }
  return 0;
}

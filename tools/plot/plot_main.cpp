// taskrec-plot EVENTS.jsonl --out DIR: the run's plots as PNG (task probability, predicted subtasks,
// stage timing). Exit 2 on bad input, naming the file and line; 1 when a plot cannot be written.
#include <iostream>
#include <string>

#include "tools/plot/events_plot.hpp"

int main(int argc, char** argv) {
  std::string events, out;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: taskrec-plot EVENTS.jsonl --out DIR\n"
                   "  writes task_probability.png, predicted_subtasks.png (from the step events) and\n"
                   "  stage_timing.png (from the stats event) into DIR\n";
      return 0;
    }
    if (a == "--out") {
      if (k + 1 >= argc) {
        std::cerr << "taskrec-plot: --out needs a folder\n";
        return 2;
      }
      out = argv[++k];
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "taskrec-plot: unknown option `" << a << "`\n";
      return 2;
    } else if (events.empty()) {
      events = a;
    } else {
      std::cerr << "taskrec-plot: one events file only (got `" << events << "` and `" << a << "`)\n";
      return 2;
    }
  }
  if (events.empty() || out.empty()) {
    std::cerr << "usage: taskrec-plot EVENTS.jsonl --out DIR\n";
    return 2;
  }
  try {
    const auto r = taskrec::tools::plot_events(events, out);
    std::cout << "taskrec-plot: " << r.lines << " events, " << r.steps << " steps"
              << (r.stats ? ", stats" : ", no stats event (the run did not finish?)");
    for (const auto& [type, n] : r.other_types) std::cout << ", " << n << " " << type << " (not plotted)";
    std::cout << "\n";
    for (const auto& p : r.written) std::cout << "  " << p << "\n";
  } catch (const taskrec::tools::PlotOutputError& e) {
    std::cerr << "taskrec-plot: " << e.what() << "\n";
    return 1;  // an output that cannot be written
  } catch (const std::exception& e) {
    std::cerr << "taskrec-plot: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

#pragma once
// Writes the paper experiments' results: DIR/summary.json and the figures (PNG) like the paper's 5-9.
#include <string>
#include <vector>

#include "tools/dbn/paper.hpp"

namespace taskrec::tools {

// The figures the paper's claims are read from, per run (also in summary.json under "checks").
struct PaperChecks {
  double tie_gap = 0.0;            // Prepare Tea I: max |p(tea) - p(coffee)| before the tea box
  double min_tea_after_box = 0.0;  // Prepare Tea I: min p(tea) from the tea box on
  bool next_has_both_boxes = false;  // Prepare Tea I: after Release Cup, take tea_box and take coffee_box listed
  double tea_at_3 = 0.0;           // Prepare Tea II: p(tea) at t = 3
  double min_tea_from_3 = 0.0;     // Prepare Tea II: min p(tea) for t >= 3
  std::string corrected_label;     // Prepare Food: the corrected object at the unknown step
  double corrected_p = 0.0;
};

PaperChecks paper_checks(const io::ModelConfig& config, const PaperRun& run);

// Returns false with `error` naming the file that could not be written.
bool write_paper_report(const io::ModelConfig& config, const std::vector<PaperRun>& runs, const std::string& dir,
                        std::vector<std::string>& written, std::string& error);

}  // namespace taskrec::tools

#pragma once
// One observation line of the DBN tools: `ACTION OBJECT` with hard labels (`unknown` allowed for either,
// `nothing` alone for (none, none)), or a JSON object with soft evidence:
//   {"action":{"take":0.9,"release":0.1},"object":{"cup":0.7,"boiler":0.3}}
// where either side may also be a single label string ("take", "unknown"). Labels not listed get 0.
#include <string>

#include "algo/dbn/evidence.hpp"
#include "algo/dbn/task_model.hpp"

namespace taskrec::tools {

enum class LineKind { kBlank, kEvidence, kError };

// Blank lines and `#` comments are kBlank. On kError, `error` says what is wrong (no file or line).
LineKind parse_evidence_line(const dbn::TaskModel& model, const std::string& line, dbn::Evidence& evidence,
                             std::string& error);

}  // namespace taskrec::tools

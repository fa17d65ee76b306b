#pragma once
// The summary `taskrec` prints after a run: the frames and faults, the cycle's timing, the task the DBN
// recognised, the observations and their scores against the truth, and with --budget-report each stage's
// share of the frame period.
#include <cstdint>
#include <iosfwd>
#include <string>

#include "firmware_like/app/taskrec_app.hpp"
#include "firmware_like/loop/runtime.hpp"
#include "firmware_like/score/loop_scoring.hpp"

namespace taskrec::app {

void summary(std::ostream& s, const AppOptions& o, const std::string& source, const loop::Runtime& rt,
             const score::LoopScoring& scoring, std::int64_t period_us, double wall_s);

}  // namespace taskrec::app

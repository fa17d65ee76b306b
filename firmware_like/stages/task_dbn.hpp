#pragma once
// The task DBN as the loop feeds it: one recogniser shared by `task` (real perception) and
// `oracle_perception`; each observation steps it and writes the `step` (or `skip`) event, and the summary
// for the `stats` event and the binary's report is kept here.
#include <cstddef>
#include <memory>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/loop/hal_set.hpp"

namespace taskrec::loop {

struct DbnSummary {
  bool active = false;
  std::size_t slices = 0;
  long recognized = -1;          // the task recognised at the end, -1 none
  long first_recognized = -1;    // the first task ever recognised, and its slice
  std::size_t first_slice = 0;
  double p_top = 0;              // the most probable task's probability at the end
  long top = -1;
};

class TaskDbn {
 public:
  void init(const StageContext& ctx, const dbn::TaskModel& model, const dbn::RecognizerOptions& options);
  bool active() const { return recognizer_ != nullptr; }
  // Steps the DBN with `evidence` seen at frame `frame`, writes the step event; a refusal is a fault.
  const dbn::StepReport& step(const dbn::Evidence& evidence, std::uint64_t cycle, std::int64_t t_us,
                              std::uint64_t frame);
  const dbn::StepReport& last() const { return last_; }
  const dbn::TaskRecognizer* recognizer() const { return recognizer_.get(); }
  const DbnSummary& summary() const { return summary_; }

 private:
  StageContext ctx_;
  std::unique_ptr<dbn::TaskRecognizer> recognizer_;
  dbn::StepReport last_{};
  DbnSummary summary_;
};

}  // namespace taskrec::loop

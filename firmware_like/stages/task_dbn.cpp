#include "firmware_like/stages/task_dbn.hpp"

#include <cstdio>

#include "firmware_like/events/step_event.hpp"

namespace taskrec::loop {

void TaskDbn::init(const StageContext& ctx, const dbn::TaskModel& model, const dbn::RecognizerOptions& options) {
  ctx_ = ctx;
  recognizer_ = std::make_unique<dbn::TaskRecognizer>(model, options);
  summary_.active = true;
}

const dbn::StepReport& TaskDbn::step(const dbn::Evidence& evidence, std::uint64_t cycle, std::int64_t t_us,
                                     std::uint64_t frame) {
  EventLog& log = *ctx_.log;
  last_ = recognizer_->observe(evidence);
  const dbn::StepReport& r = last_;
  if (r.status != Status::kOk) {
    std::snprintf(log.message(), EventLog::kMessageBytes, "frame %llu: the task DBN refused the observation: %s",
                  static_cast<unsigned long long>(frame), to_string(r.status));
    log.fault(Fault::kEvidenceRejected, "invalid_argument", log.message(), cycle, t_us);
  }
  log.writer().clear();
  if (events::write_step_event(log.writer(), *recognizer_, r, log.seq())) log.send();
  if (r.accepted) {
    ++summary_.slices;
    summary_.recognized = r.recognized;
    if (r.recognized >= 0 && summary_.first_recognized < 0) {
      summary_.first_recognized = r.recognized;
      summary_.first_slice = r.t;
    }
    const auto& belief = recognizer_->filter().task_belief();
    summary_.top = -1;
    summary_.p_top = 0;
    for (std::size_t t = 0; t < belief.size(); ++t) {
      if (belief[t] > summary_.p_top) {
        summary_.p_top = belief[t];
        summary_.top = static_cast<long>(t);
      }
    }
  }
  return last_;
}

}  // namespace taskrec::loop

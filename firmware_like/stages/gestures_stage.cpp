#include "firmware_like/stages/gestures_stage.hpp"

#include "algo/dbn/task_model.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/stages/sensor_stages.hpp"

namespace taskrec::loop {

bool GesturesStage::init(const StageContext& ctx, const std::string& path, std::string& error) {
  ctx_ = ctx;
  io::GestureConfig gc;
  if (!io::load_gesture_config(path, gc, error)) return false;
  gestures_ = std::make_unique<runtime::GestureStage>();
  if (gestures_->init(gc) != Status::kOk) {
    error = path + ": the gesture models do not fit the recogniser (capacity or dimensions)";
    return false;
  }
  action_.assign(gc.names.size(), -1);
  for (std::size_t g = 0; g < gc.names.size(); ++g) {
    if (ctx.model) action_[g] = io::find_name(ctx.model->action_names, gc.names[g]);
    if (gc.names[g] == "point") point_ = static_cast<int>(g);
  }
  return true;
}

void GesturesStage::run(CycleData& c) {
  if (!c.frame_ok) return;
  read_truth(*ctx_.hal, c);
  hal::Skeleton sk = c.skeleton;
  if (!c.skeleton_ok) {
    sk.tracked = false;  // a missing skeleton is a missing frame for the HMMs, never an invented one
    sk.frame = c.frame.number;
  }
  hand::record(c.hand_history, c.frame.number, sk, c.skeleton_ok, c.hand);
  const actions::GestureFrame& g = gestures_->push(sk);
  if (g.has_event) on_gesture(c, g.event);
  // A hand that rests may have put down what it held without a gesture event: once it rests while an
  // object is thought held, the table is looked at again (once per rest). Not while the spotter may still
  // report a gesture of these frames (the release itself, late). (The spotting network's own view is no
  // rest detector: a take's first state can lead through a rest.)
  if (!c.rest.update(c.hand_history, c.frame.number, c.hand)) c.held.moved();
  if (c.rest.resting() && !c.has_pending && !gestures_->busy() && c.held.rest(c.hand_full(), c.tracked.row)) {
    c.segment_requested = true;
  }
}

bool GesturesStage::flush(CycleData& c) {
  actions::GestureEvent e;
  if (!gestures_->flush(e)) return false;
  on_gesture(c, e);
  return true;
}

void GesturesStage::on_gesture(CycleData& c, const actions::GestureEvent& e) {
  ++spotted_;
  c.last_gesture = e.gesture;
  c.last_gesture_frame = e.end_frame;
  events::ActionEvent a;
  a.cycle = c.cycle;
  a.frame = c.frame.number;
  a.gesture = gestures_->name(e.gesture);
  a.start_frame = e.start_frame;
  a.end_frame = e.end_frame;
  a.confidence = e.confidence;
  a.best = e.count < events::ActionEvent::kMaxBest ? e.count : events::ActionEvent::kMaxBest;
  for (std::size_t k = 0; k < a.best; ++k) {
    a.best_gesture[k] = gestures_->name(e.nbest[k].gesture);
    a.best_p[k] = e.nbest[k].p;
  }
  ctx_.log->emit(a);
  if (e.gesture == point_) c.segment_requested = true;
  if (action_of(e.gesture) >= 0 && observe_) {
    c.pending = e;
    c.has_pending = true;
  }
}

}  // namespace taskrec::loop

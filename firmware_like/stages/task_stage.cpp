#include "firmware_like/stages/task_stage.hpp"

#include <algorithm>
#include <string_view>

#include "algo/dbn/task_model.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/stages/sensor_stages.hpp"

namespace taskrec::loop {

namespace {

// The object evidence from a row of class probabilities, normalised; none or an all-zero row is `unknown`.
void set_object_evidence(dbn::Evidence& ev, const scene::ObjectRow* row) {
  double total = 0;
  if (row) {
    for (std::size_t o = 0; o < ev.objects; ++o) total += (*row)[o];
  }
  if (!(total > 0)) {
    ev.set_object(dbn::Evidence::kUnknown);
    return;
  }
  for (std::size_t o = 0; o < ev.objects; ++o) ev.object[o] = (*row)[o] / total;
}

}  // namespace

void TaskStage::init(const StageContext& ctx, const GesturesStage& gestures, TaskDbn& dbn, TrackStage* track) {
  ctx_ = ctx;
  gestures_ = &gestures;
  dbn_ = &dbn;
  track_ = track;
  take_ = io::find_name(ctx.model->action_names, "take");
  release_ = io::find_name(ctx.model->action_names, "release");
}

void TaskStage::run(CycleData& c) {
  Vec3 put_down;
  if (c.held.take_put_down(put_down)) {
    // Before the gesture waiting to be observed, if one is: the put-down came before it.
    const std::uint64_t before = c.has_pending ? std::min(c.frame.number, c.pending.start_frame) : c.frame.number;
    if (release_ >= 0 && c.hand_full()) infer_release(c, before, &put_down);
  }
  if (!c.has_pending) return;
  c.has_pending = false;
  const actions::GestureEvent& e = c.pending;
  const dbn::TaskModel& m = *ctx_.model;
  dbn::Evidence ev;
  ev.reset(m.objects(), m.actions());
  // The action: the spotter's n-best over the gestures the DBN knows, renormalised.
  double sum = 0;
  for (std::size_t k = 0; k < e.count; ++k) {
    const long a = gestures_->action_of(static_cast<int>(e.nbest[k].gesture));
    if (a >= 0) {
      ev.action[static_cast<std::size_t>(a)] += e.nbest[k].p;
      sum += e.nbest[k].p;
    }
  }
  const long action = gestures_->action_of(e.gesture);
  if (sum > 0) {
    for (std::size_t a = 0; a < ev.actions; ++a) ev.action[a] /= sum;
  } else {
    ev.set_action(action);
  }
  // A take is of a free hand: whatever was still followed or held was put down, its release missed by the
  // spotter (a release with nearly no motion). The release is inferred and observed first.
  if (action == take_ && release_ >= 0 && c.hand_full()) infer_release(c, e.start_frame, nullptr);
  if (action == take_) {
    stop_tracking(c);
    c.held.take();
  }
  // The object: for a take, the table object the hand came nearest to during the gesture, which the
  // tracker then follows from there (moved with the hand since); otherwise the object in the hand, else
  // the nearest one the hand reached. Pouring and cutting are done with the object in the hand: without one,
  // the object is unknown (the DBN's prediction corrects it), never the table object the tool works on.
  const scene::ObjectRow* row = nullptr;
  if (action == take_ || (action == release_ && !c.tracked.active && !c.held.holding())) {
    std::uint64_t grasp = 0;
    const io::PerceptionSettings& ps = ctx_.config->perception;
    const long n = hand::reached_object(c.hand_history, c.scene, e.start_frame, e.end_frame, ps.grasp_radius_m,
                                        ps.reach_m, grasp);
    if (n >= 0 && action == take_ && track_) {
      const hand::HandSample* then = c.hand_history.at(grasp);
      Vec3 shift;
      if (c.hand.ok && then) shift = c.hand.p - then->p;
      track_->start(c, static_cast<std::size_t>(n), shift);
    }
    if (n >= 0) row = &c.scene[static_cast<std::size_t>(n)].p;
  }
  if (c.tracked.active) {
    row = &c.tracked.row;
  } else if (c.held.holding() && action != take_) {
    row = &c.held.row();  // held, not followed: the label the DBN gave it
  }
  set_object_evidence(ev, row);
  observe(c, ev, e.start_frame, e.end_frame, false, nullptr);
}

void TaskStage::infer_release(CycleData& c, std::uint64_t before, const Vec3* put_down) {
  dbn::Evidence evidence;
  evidence.reset(ctx_.model->objects(), ctx_.model->actions());
  evidence.set_action(release_);
  set_object_evidence(evidence, c.tracked.active ? &c.tracked.row : &c.held.row());
  const std::uint64_t from = std::min(last_observed_end_ + 1, before);
  observe(c, evidence, from, std::max(from, before > 0 ? before - 1 : 0), true, put_down);
}

void TaskStage::report(events::JsonWriter& w) const {
  w.key("observations");
  w.integer(static_cast<long long>(observations_));
  w.key("corrections");
  w.integer(static_cast<long long>(corrections_));
  w.key("inferred");
  w.integer(static_cast<long long>(inferred_));
}

void TaskStage::observe(CycleData& c, const dbn::Evidence& ev, std::uint64_t start, std::uint64_t end, bool inferred,
                        const Vec3* put_down) {
  const dbn::TaskModel& m = *ctx_.model;
  ++observations_;
  inferred_ += inferred;
  last_observed_end_ = std::max(last_observed_end_, end);
  const long top_action = ev.top_action(), top_object = ev.top_object();
  events::ObservationEvent o;
  o.cycle = c.cycle;
  o.frame = c.frame.number;
  o.perception = "real";
  o.source = inferred ? "inferred" : "gesture";
  o.action = top_action >= 0 ? m.action_names[static_cast<std::size_t>(top_action)].c_str() : "unknown";
  o.object = top_object >= 0 ? m.object_names[static_cast<std::size_t>(top_object)].c_str() : "unknown";
  o.has_frames = true;
  o.start_frame = start;
  o.end_frame = end;
  ctx_.log->emit(o);
  const dbn::StepReport& r = dbn_->step(ev, c.cycle, c.time_us, c.frame.number);
  // What was observed and what the DBN made of it, for scoring against a truth outside the loop.
  c.observed.add({c.frame.number, start, end, top_action, top_object, r.accepted,
                  r.accepted ? r.corrected_action.label : -1, r.accepted ? r.corrected_object.label : -1});
  if (r.accepted && r.corrected_object.label >= 0 && r.corrected_object.label != top_object) ++corrections_;
  if (r.accepted && r.corrected_object.label >= 0) {
    scene::ObjectRow corrected{};
    const auto& co = dbn_->recognizer()->corrected_objects();
    for (std::size_t k = 0; k < m.objects() && k < co.size(); ++k) corrected[k] = co[k];
    if (c.tracked.active) {
      // The corrected object replaces the tracked object's label (the paper's feedback).
      c.tracked.row = corrected;
      c.tracked.label = r.corrected_object.label;
      c.tracked.p = static_cast<float>(r.corrected_object.p);
    }
    // The hand holds what the DBN made of it, whether or not the tracker follows it.
    if ((take_ >= 0 && top_action == take_) || c.held.holding()) c.held.hold(corrected);
  }
  // The corrected action is fed back too: a release the spotter took for a cut (the board's) still frees the
  // hand.
  const long done = r.accepted && r.corrected_action.label >= 0 ? r.corrected_action.label : top_action;
  if (release_ >= 0 && done == release_) {
    c.held.release();
    if (!c.tracked.active) return;
    // Put down where it was seen on the table, or else where it was at the arm's farthest stretch of the
    // release, not where the tracker, pulled by the hand going back to rest, has it now.
    std::uint64_t at = 0;
    if (put_down) {
      c.tracked.position = *put_down;
    } else if (hand::farthest_stretch(c.hand_history, start, end, at)) {
      const hand::HandSample* h = c.hand_history.at(at);
      if (h && h->object_ok) c.tracked.position = h->object;
    }
    stop_tracking(c);
  }
}

void OracleStage::init(const StageContext& ctx, TaskDbn& dbn, const TruthLabels& labels) {
  ctx_ = ctx;
  dbn_ = &dbn;
  labels_ = &labels;
}

void OracleStage::run(CycleData& c) {
  if (!c.frame_ok) return;
  if (ctx_.hal->truth->truth(c.frame.number, c.truth) != hal::HalStatus::kOk) return;
  c.truth_ok = true;
  const hal::GroundTruth& t = c.truth;
  // A slice: the person began a new (action, object) subtask. Driven by change rather than by the frame
  // that ends a gesture, so a dropped frame cannot lose a slice.
  if (t.subtask_action < 0 || (t.subtask_action == last_action_ && t.subtask_object == last_object_)) return;
  last_action_ = t.subtask_action;
  last_object_ = t.subtask_object;
  const long action = labels_->action[static_cast<std::size_t>(t.subtask_action)];
  const long object = t.subtask_object >= 0 && static_cast<std::size_t>(t.subtask_object) < labels_->objects
                          ? labels_->object[static_cast<std::size_t>(t.subtask_object)]
                          : -1;
  evidence_.reset(ctx_.model->objects(), ctx_.model->actions());
  evidence_.set_action(action);
  evidence_.set_object(object);
  events::ObservationEvent o;
  o.cycle = c.cycle;
  o.frame = c.frame.number;
  o.perception = "oracle";
  o.source = "truth";
  o.action = hal::kGestureNames[static_cast<std::size_t>(t.subtask_action)];
  o.object = t.subtask_object >= 0 ? ctx_.hal->truth->object_name(static_cast<std::size_t>(t.subtask_object)) : nullptr;
  ctx_.log->emit(o);
  dbn_->step(evidence_, c.cycle, c.time_us, c.frame.number);
}

}  // namespace taskrec::loop

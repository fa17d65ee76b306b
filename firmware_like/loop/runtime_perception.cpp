// The perception stages of the loop (issue 6, the paper's Fig. 1): gestures (the HMMs and the spotter on
// the skeleton), objects (segmentation and the SVM, on the first cycle and on each point gesture), track
// (the particle filter on the object in the right hand) and task (the (action, object) observation of a
// spotted gesture -> the task DBN -> the corrected object label fed back to the tracked object). Nothing
// here allocates after init(); faults are counted and reported as events.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "algo/objects/depth_to_points.hpp"
#include "firmware_like/events/step_event.hpp"
#include "firmware_like/io/gesture_config.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "firmware_like/loop/runtime.hpp"

namespace taskrec::loop {

namespace {

constexpr std::size_t kTruthRing = 512;
// An object's lowest point is within this of the table plane, m: the plane distance (1 cm) and a voxel
// (1 cm) of margin, plus the sensor's noise at 1.5 m.
constexpr float kMaxStandingGap = 0.04f;
// The trunk below the torso joint (the person's belly at the table's edge): a capsule of this radius
// (a torso's half depth, 14 cm in the simulator's body, plus 3 cm) along the table's normal down from the
// joint, at most kTrunkDrop long (the joint is about 25 cm above the hips), m.
constexpr float kTrunkRadius = 0.17f;
constexpr float kTrunkDrop = 0.30f;
// Frames the hand rests (stays within kStillRadius) before the table is checked for the object it is
// thought to hold: half a second.
constexpr std::uint32_t kRestCheckFrames = 15;
constexpr float kStillRadius = 0.04f;  // m: the Kinect's joint noise is about 2 cm
// The held object is on the table again when the new scene has an object of its class, this sure, this far
// from the hand (m) and from every object of the scene before (m; a new place, not one already taken).
constexpr double kPutDownProbability = 0.8;
constexpr float kPutDownFromHand = 0.15f;
constexpr float kPutDownNew = 0.06f;
constexpr std::size_t kHandRing = Runtime::kHandRing;  // frames of truth kept: longer than any gesture's report delay

float distance(const float* a, const float* b) {
  const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The object evidence from a row of class probabilities, normalised; none or an all-zero row is `unknown`.
template <class Row>
void set_object_evidence(dbn::Evidence& ev, const Row* row) {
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

// Whether the segment from `a` to `b` passes through the box [lo - margin, hi + margin] (slabs: the part
// of the segment's parameter range inside each axis' slab, intersected).
bool segment_hits_box(const float* a, const float* b, const float* lo, const float* hi, float margin) {
  float t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    const float l = lo[k] - margin, h = hi[k] + margin, d = b[k] - a[k];
    if (std::fabs(d) < 1e-9f) {
      if (a[k] < l || a[k] > h) return false;
      continue;
    }
    float u0 = (l - a[k]) / d, u1 = (h - a[k]) / d;
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    if (t0 > t1) return false;
  }
  return true;
}

// The distance from `p` to the segment from `a` along the unit vector `u` for `length` metres.
float segment_distance(const float* p, const float* a, const float* u, float length) {
  const float d[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const float t = std::clamp(d[0] * u[0] + d[1] * u[1] + d[2] * u[2], 0.0f, length);
  const float q[3] = {a[0] + t * u[0], a[1] + t * u[1], a[2] + t * u[2]};
  return distance(p, q);
}

long argmax(const double* v, std::size_t n, double& best) {
  long k = -1;
  best = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (v[i] > best) {
      best = v[i];
      k = static_cast<long>(i);
    }
  }
  return k;
}

double rounded(double v) { return std::round(v * 10000.0) / 10000.0; }

}  // namespace

const char* Runtime::perception() const {
  if (gestures_ && recognizer_ && hal_.skeleton) return "real";
  return dbn_.active ? "oracle" : "none";
}

bool Runtime::init_perception(const io::ModelConfig* model, std::string& error) {
  const io::PerceptionSettings& ps = config_.perception;
  if (!ps.gestures.empty()) {
    io::GestureConfig gc;
    if (!io::load_gesture_config(ps.gestures, gc, error)) return false;
    gestures_ = std::make_unique<runtime::GestureStage>();
    if (gestures_->init(gc) != Status::kOk) {
      error = ps.gestures + ": the gesture models do not fit the recogniser (capacity or dimensions)";
      return false;
    }
    gesture_action_.assign(gc.names.size(), -1);
    for (std::size_t g = 0; g < gc.names.size(); ++g) {
      if (model) gesture_action_[g] = io::find_name(model->model.action_names, gc.names[g]);
      if (gc.names[g] == "point") point_gesture_ = static_cast<int>(g);
    }
  }
  if (!ps.objects.empty()) {
    auto om = std::make_unique<objects::ObjectModel>();
    if (!io::load_objects_model(ps.objects, *om, error)) return false;
    object_recognizer_ = std::make_unique<objects::ObjectRecognizer>();
    if (object_recognizer_->configure(*om) != Status::kOk) {
      error = ps.objects + ": the object model does not fit the recogniser (capacity or dimensions)";
      return false;
    }
    svm_to_model_.assign(om->classes, -1);
    for (std::size_t c = 0; c < om->classes; ++c) {
      if (model) svm_to_model_[c] = io::find_name(model->model.object_names, om->names[c]);
    }
    objects::SegmenterConfig sc;
    sc.voxel_m = ps.voxel_m;
    sc.plane_distance_m = ps.plane_distance_m;
    sc.tolerance_m = ps.tolerance_m;
    sc.min_cluster_points = ps.min_cluster_points;
    for (int a = 0; a < 3; ++a) {
      sc.crop_min[a] = ps.workspace_min[a];
      sc.crop_max[a] = ps.workspace_max[a];
    }
    sc.max_height_m = 0.6f;  // taller than the tallest kitchen object (the 27 cm boiler), lower than a person
    if (objects::Segmenter::validate(sc) != Status::kOk) {
      error = config_.path + ": perception: the segmentation settings are out of range (voxel, tolerance)";
      return false;
    }
    segmenter_ = std::make_unique<objects::Segmenter>(sc);
    objects::TrackerConfig tc;
    tc.particles = ps.particles;
    tc.voxel_m = std::clamp(ps.voxel_m, 0.005f, 0.02f);
    if (objects::Tracker::validate(tc) != Status::kOk) {
      error = config_.path + ": perception: `particles` must be at most " + std::to_string(capacity::kMaxParticles);
      return false;
    }
    tracker_ = std::make_unique<objects::Tracker>(tc);
    points_.assign(3 * hal::kPixels, std::numeric_limits<float>::quiet_NaN());
    seg_rgb_.assign(3 * hal::kPixels, 0);
    track_points_.assign(3 * hal::kPixels, 0.0f);
  }
  if (model) {
    take_action_ = io::find_name(model->model.action_names, "take");
    release_action_ = io::find_name(model->model.action_names, "release");
  }
  truth_ring_.assign(kTruthRing, TruthRow{});
  hand_ring_.assign(kHandRing, HandRow{});
  return true;
}

// --- gestures: the skeleton through the HMMs and the spotter ---------------------------------------------

void Runtime::stage_gestures() {
  if (!frame_ok_) return;
  if (hal_.truth && !truth_ok_) truth_ok_ = hal_.truth->truth(frame_.number, truth_) == hal::HalStatus::kOk;
  if (truth_ok_) {
    TruthRow& row = truth_ring_[frame_.number % kTruthRing];
    row.frame = frame_.number;
    row.gesture = static_cast<int>(truth_.gesture);
    row.object = truth_.gesture_object;
    if (truth_.subtask_action >= 0 &&
        (truth_.subtask_action != last_true_action_ || truth_.subtask_object != last_true_object_)) {
      last_true_action_ = truth_.subtask_action;
      last_true_object_ = truth_.subtask_object;
      ++obs_.true_subtasks;
    }
  }
  hal::Skeleton sk = skeleton_;
  if (!skeleton_ok_) {
    sk.tracked = false;  // a missing skeleton is a missing frame for the HMMs, never an invented one
    sk.frame = frame_.number;
  }
  const auto& rh = sk[hal::Joint::kRightHand];
  hand_ok_ = skeleton_ok_ && sk.tracked && rh.confidence > 0;
  if (hand_ok_) {
    hand_[0] = rh.x;
    hand_[1] = rh.y;
    hand_[2] = rh.z;
  }
  HandRow& h = hand_ring_[frame_.number % kHandRing];
  h.frame = frame_.number;
  h.ok = hand_ok_;
  std::copy(hand_, hand_ + 3, h.p);
  // The forearm's direction, elbow to hand.
  const auto& re = sk[hal::Joint::kRightElbow];
  const float fa[3] = {rh.x - re.x, rh.y - re.y, rh.z - re.z};
  const float len = std::sqrt(fa[0] * fa[0] + fa[1] * fa[1] + fa[2] * fa[2]);
  h.u_ok = hand_ok_ && re.confidence > 0 && len > 0.05f && std::isfinite(len);
  for (int a = 0; a < 3; ++a) h.u[a] = h.u_ok ? fa[a] / len : 0.0f;
  const auto& torso = sk[hal::Joint::kTorso];
  h.object_ok = false;
  h.torso_ok = hand_ok_ && torso.confidence > 0;
  h.torso[0] = torso.x;
  h.torso[1] = torso.y;
  h.torso[2] = torso.z;
  const actions::GestureFrame& g = gestures_->push(sk);
  if (g.has_event) on_gesture(g.event);
  // A hand that rests may have put down what it held without a gesture event: once it has stayed within
  // kStillRadius for kRestCheckFrames while an object is thought held, look at the table again (once per
  // hold). (The spotting network's own view is no rest detector: a take's first state can lead through a
  // rest.)
  bool still = hand_ok_;
  if (still) rest_frames_ = rest_frames_ < kRestCheckFrames ? rest_frames_ + 1 : rest_frames_;
  for (std::uint32_t k = 1; still && k < rest_frames_; ++k) {
    const HandRow& before = hand_ring_[(frame_.number - k) % kHandRing];
    still = before.frame == frame_.number - k && before.ok && distance(before.p, hand_) < kStillRadius;
  }
  if (!still) {
    rest_frames_ = hand_ok_ ? 1 : 0;
    // The hand moves again after a check that found nothing: its next rest may be checked.
    if (held_checked_ && !check_held_ && !seg_check_held_) held_checked_ = false;
  }
  // Not while the spotter may still report a gesture of these frames (the release itself, late).
  if (rest_frames_ >= kRestCheckFrames && hand_full() && !held_checked_ && !has_pending_ &&
      !gestures_->busy()) {
    held_checked_ = true;
    check_held_ = true;
    segment_requested_ = true;
  }
}

void Runtime::on_gesture(const actions::GestureEvent& e) {
  ++obs_.gestures;
  last_gesture_ = e.gesture;
  last_gesture_frame_ = e.end_frame;
  begin_frame_event("action");
  w_->key("gesture");
  w_->string(gestures_->name(e.gesture));
  w_->key("start_frame");
  w_->integer(static_cast<long long>(e.start_frame));
  w_->key("end_frame");
  w_->integer(static_cast<long long>(e.end_frame));
  w_->key("confidence");
  w_->number(rounded(e.confidence));
  w_->key("nbest");
  w_->begin_array();
  for (std::size_t k = 0; k < e.count && k < 4; ++k) {
    w_->begin_object();
    w_->key("gesture");
    w_->string(gestures_->name(e.nbest[k].gesture));
    w_->key("p");
    w_->number(rounded(e.nbest[k].p));
    w_->end_object();
  }
  w_->end_array();
  emit();
  if (e.gesture == point_gesture_) segment_requested_ = true;
  const long action = e.gesture >= 0 && static_cast<std::size_t>(e.gesture) < gesture_action_.size()
                          ? gesture_action_[static_cast<std::size_t>(e.gesture)]
                          : -1;
  if (action >= 0 && recognizer_) {
    pending_ = e;
    has_pending_ = true;
  }
}

// --- objects: segmentation and recognition, on the first cycle and on each point gesture ----------------

void Runtime::stage_objects() {
  objects::Segmenter& seg = *segmenter_;
  if (seg_phase_ == 0) {
    // A new segmentation waits for the recognition of the last one to finish.
    if (!frame_ok_ || !segment_requested_ || recognizing_) return;
    segment_requested_ = false;
    ++obs_.segmentations;
    const hal::Intrinsics& k = config_.kinect.rgb;
    const objects::Intrinsics in{static_cast<float>(k.fx), static_cast<float>(k.fy), static_cast<float>(k.cx),
                                 static_cast<float>(k.cy)};
    objects::depth_to_points(frame_.depth_mm, hal::kWidth, hal::kHeight, in, 0.001f, points_.data());
    seg_status_ = seg.voxelize(points_.data(), hal::kPixels);
    seg_has_rgb_ = frame_.has_rgb && frame_.rgb != nullptr;
    if (seg_has_rgb_) std::copy(frame_.rgb, frame_.rgb + 3 * hal::kPixels, seg_rgb_.begin());
    seg_skeleton_ok_ = skeleton_ok_;
    seg_skeleton_ = skeleton_;
    seg_frame_ = frame_.number;
    seg_check_held_ = check_held_;  // the rest check is answered by this segmentation, not an older one
    check_held_ = false;
    seg_phase_ = 1;
    return;
  }
  if (seg_phase_ == 1) {
    if (seg_status_ == Status::kOk || seg_status_ == Status::kCapacityExceeded) seg_status_ = seg.track_plane();
    if (seg_status_ == Status::kOk || seg_status_ == Status::kCapacityExceeded) seg_status_ = seg.cluster();
    seg_phase_ = 2;
    return;
  }
  seg_phase_ = 0;
  if (seg_status_ != Status::kOk) {
    std::snprintf(message_, sizeof message_, "frame %llu: segmentation: %s (points or voxels dropped, counted)",
                  static_cast<unsigned long long>(seg_frame_), to_string(seg_status_));
    fault(Fault::kPerception, to_string(seg_status_), message_);
  }
  object_recognizer_->gather(points_.data(), seg_has_rgb_ ? seg_rgb_.data() : nullptr, hal::kPixels, seg);
  // The clusters that are the person (an arm reaching over the table joins the body, a hand resting on the
  // table is a cluster of its own, a piece of forearm over the table one too) hold a joint or a bone of the
  // arms (torso-elbow, elbow-hand) within 5 cm: they are not objects. Decided with the segmented frame's joints.
  for (std::size_t c = 0; c < seg.cluster_count(); ++c) {
    const objects::Cluster& cl = seg.cluster_at(c);
    bool body = false;
    if (seg_skeleton_ok_ && seg_skeleton_.tracked) {
      using J = hal::Joint;
      constexpr J kBones[4][2] = {{J::kTorso, J::kRightElbow}, {J::kRightElbow, J::kRightHand},
                                  {J::kTorso, J::kLeftElbow}, {J::kLeftElbow, J::kLeftHand}};
      for (const auto& bone : kBones) {
        const auto &qa = seg_skeleton_[bone[0]], &qb = seg_skeleton_[bone[1]];
        if (qa.confidence <= 0 && qb.confidence <= 0) continue;
        // A joint that is not tracked leaves the other end alone: a point, as before bones were checked.
        const float a[3] = {qa.x, qa.y, qa.z}, b[3] = {qb.x, qb.y, qb.z};
        const float* from = qa.confidence > 0 ? a : b;
        const float* to = qb.confidence > 0 ? b : a;
        body = body || segment_hits_box(from, to, cl.min, cl.max, 0.05f);
      }
      // The trunk below the torso joint: the joint is the trunk's centre, the hips are at about the table's
      // height, so a person leaning over the table's edge puts the belly into the table's clusters. A
      // cluster with a point within kTrunkRadius of the line from the torso joint down to the plane
      // (along its normal, at most kTrunkDrop) is the person.
      const auto& t = seg_skeleton_[J::kTorso];
      if (!body && t.confidence > 0 && seg.plane().found) {
        const float top[3] = {t.x, t.y, t.z};
        const float h = seg.plane().distance(top);
        const float side = h >= 0 ? 1.0f : -1.0f;  // u: the normal turned away from the torso, to the plane
        const float u[3] = {-side * seg.plane().a, -side * seg.plane().b, -side * seg.plane().c};
        const float length = std::min(std::fabs(h), kTrunkDrop);
        const float* pts = object_recognizer_->cluster_points(c);
        for (std::size_t i = 0; i < object_recognizer_->cluster_size(c) && !body; ++i) {
          body = segment_distance(&pts[3 * i], top, u, length) < kTrunkRadius;
        }
      }
    }
    is_body_[c] = body;
  }
  recognizing_ = true;
  recognize_wait_ = true;  // from the next cycle: this one carried the colours and the body test
  next_cluster_ = 0;
  staged_.count = 0;
}

// Describes and classifies up to `perception.recognize_per_cycle` clusters of the last segmentation per
// cycle, so that no cycle carries a whole scene's recognition; the new scene replaces the old one when all
// are done (the `objects` event).
void Runtime::stage_recognize() {
  if (!recognizing_) return;
  if (recognize_wait_) {
    recognize_wait_ = false;
    return;
  }
  objects::Segmenter& seg = *segmenter_;
  const std::size_t n_objects = model_ ? model_->objects() : 0;
  std::array<float, objects::kDescriptorLength> descriptor{};
  std::array<objects::ClassProbability, capacity::kMaxObjectClasses> best{};
  for (std::size_t done = 0; next_cluster_ < seg.cluster_count() && done < config_.perception.recognize_per_cycle;
       ++next_cluster_) {
    const std::size_t c = next_cluster_;
    if (is_body_[c]) continue;
    ++done;
    const objects::Cluster& cl = seg.cluster_at(c);
    // Objects stand on the table: a cluster whose lowest point floats above it is a piece of an arm.
    {
      const float* pts = object_recognizer_->cluster_points(c);
      float lowest = 1e9f;
      for (std::size_t i = 0; i < object_recognizer_->cluster_size(c); ++i) {
        lowest = std::min(lowest, seg.plane().distance(&pts[3 * i]));
      }
      if (lowest > kMaxStandingGap) continue;
    }
    if (object_recognizer_->describe(c, descriptor.data()) != Status::kOk) continue;
    if (object_recognizer_->classify(descriptor.data(), best.data(), 1) != Status::kOk) continue;
    const std::size_t n = staged_.count++;
    SceneObject& o = staged_.objects[n];
    object_recognizer_->centre(c, best[0].label, o.centroid);
    std::copy(cl.min, cl.min + 3, o.min);
    std::copy(cl.max, cl.max + 3, o.max);
    o.points = cl.points;
    ObjectRow& row = staged_.p[n];
    row.fill(0.0);
    const float* prob = object_recognizer_->probabilities();
    for (std::size_t j = 0; j < svm_to_model_.size(); ++j) {
      if (svm_to_model_[j] >= 0 && static_cast<std::size_t>(svm_to_model_[j]) < n_objects) {
        row[static_cast<std::size_t>(svm_to_model_[j])] += prob[j];
      }
    }
    double p = 0;
    o.label = argmax(row.data(), n_objects, p);
    o.p = static_cast<float>(p);
    // The shape relative to the centre, thinned evenly to the template's capacity.
    const float* pts = object_recognizer_->cluster_points(c);
    const std::size_t count = object_recognizer_->cluster_size(c);
    const std::size_t keep = std::min(count, capacity::kMaxTemplatePoints);
    float* t = staged_.templates[n].data();
    for (std::size_t i = 0; i < keep; ++i) {
      const std::size_t src = i * count / keep;
      for (std::size_t a = 0; a < 3; ++a) t[3 * i + a] = pts[3 * src + a] - o.centroid[a];
    }
    staged_.template_count[n] = keep;
    // The top: the centre of the points within 2 cm of the highest above the table.
    float highest = 0;
    for (std::size_t i = 0; i < count; ++i) highest = std::max(highest, seg.plane().distance(&pts[3 * i]));
    double sum[3] = {0, 0, 0};
    std::size_t m_top = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (seg.plane().distance(&pts[3 * i]) < highest - 0.02f) continue;
      for (std::size_t a = 0; a < 3; ++a) sum[a] += pts[3 * i + a];
      ++m_top;
    }
    for (int a = 0; a < 3; ++a) o.top[a] = m_top ? static_cast<float>(sum[a] / static_cast<double>(m_top)) : o.centroid[a];
  }
  if (next_cluster_ < seg.cluster_count()) return;
  // Object permanence: an object of the last scene that the new one lacks, and that lies inside a cluster
  // of the person (a hand reaching for it joined it to the arm), is still there: it is kept.
  for (std::size_t n = 0; n < scene_.count && staged_.count < capacity::kMaxClusters; ++n) {
    if (static_cast<long>(n) == tracked_scene_) continue;
    const SceneObject& old = scene_.objects[n];
    bool seen = false;
    for (std::size_t k = 0; k < staged_.count && !seen; ++k) seen = distance(old.centroid, staged_.objects[k].centroid) < 0.06f;
    if (seen) continue;
    bool hidden = false;
    for (std::size_t c = 0; c < seg.cluster_count() && !hidden; ++c) {
      if (!is_body_[c]) continue;
      const objects::Cluster& cl = seg.cluster_at(c);
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && old.centroid[a] > cl.min[a] - 0.05f && old.centroid[a] < cl.max[a] + 0.05f;
      hidden = inside;
    }
    if (!hidden) continue;
    const std::size_t k = staged_.count++;
    staged_.objects[k] = old;
    staged_.p[k] = scene_.p[n];
    staged_.templates[k] = scene_.templates[n];
    staged_.template_count[k] = scene_.template_count[n];
  }
  // The check of a resting hand: is the object it is thought to hold on the table, at a new place, away from
  // the hand? Then it was put down.
  if (seg_check_held_) {
    seg_check_held_ = false;
    const ObjectRow& held = tracked_.active ? tracked_p_ : held_p_;
    double p_held = 0;
    const long label = argmax(held.data(), n_objects, p_held);
    // The hand as it was in the segmented frame.
    const auto& rh = seg_skeleton_[hal::Joint::kRightHand];
    const bool hand_known = seg_skeleton_ok_ && seg_skeleton_.tracked && rh.confidence > 0;
    const float hand[3] = {rh.x, rh.y, rh.z};
    for (std::size_t k = 0; k < staged_.count && label >= 0 && hand_full() && !release_seen_; ++k) {
      const SceneObject& o = staged_.objects[k];
      if (o.label != label || o.p < kPutDownProbability) continue;
      if (hand_known && distance(o.centroid, hand) < kPutDownFromHand) continue;
      bool new_place = true;
      for (std::size_t n = 0; n < scene_.count && new_place; ++n) {
        if (static_cast<long>(n) == tracked_scene_) continue;  // the carried object's own row
        new_place = distance(scene_.objects[n].centroid, o.centroid) >= kPutDownNew;
      }
      if (!new_place) continue;
      release_seen_ = true;
      std::copy(o.centroid, o.centroid + 3, put_down_at_);  // where it was found: where it was put down
    }
  }
  // Publish: the scene is renumbered; the carried object keeps its own row.
  recognizing_ = false;
  scene_ = staged_;
  if (tracked_.active) tracked_scene_ = -1;
  released_scene_ = -1;
  emit_objects_event();
}

void Runtime::emit_objects_event() {
  begin_frame_event("objects");
  w_->key("plane");
  const objects::Plane& pl = segmenter_->plane();
  if (pl.found) {
    w_->begin_array();
    for (float v : {pl.a, pl.b, pl.c, pl.d}) w_->number(rounded(v));
    w_->end_array();
  } else {
    w_->null();
  }
  w_->key("clusters");
  w_->integer(static_cast<long long>(segmenter_->cluster_count()));
  w_->key("objects");
  w_->begin_array();
  for (std::size_t n = 0; n < scene_.count; ++n) {
    const SceneObject& o = scene_.objects[n];
    w_->begin_object();
    w_->key("label");
    write_object(o.label);
    w_->key("p");
    w_->number(rounded(o.p));
    w_->key("points");
    w_->integer(o.points);
    w_->key("centre");
    write_metres(o.centroid[0], o.centroid[1], o.centroid[2]);
    w_->end_object();
  }
  w_->end_array();
  emit();
}

// --- track: the object in the right hand ------------------------------------------------------------------

void Runtime::start_tracking(std::size_t n, const float* shift) {
  const float* t = scene_.templates[n].data();
  const std::size_t count = scene_.template_count[n];
  float centre[3];
  for (std::size_t a = 0; a < 3; ++a) centre[a] = scene_.objects[n].centroid[a] + shift[a];
  float* abs = track_points_.data();
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t a = 0; a < 3; ++a) abs[3 * i + a] = t[3 * i + a] + centre[a];
  }
  if (tracker_->init(centre, abs, count, hand_ok_ ? hand_ : nullptr) != Status::kOk) return;
  tracked_.active = true;
  std::copy(centre, centre + 3, tracked_.position);
  tracked_.label = scene_.objects[n].label;
  tracked_.p = scene_.objects[n].p;
  tracked_p_ = scene_.p[n];
  tracked_scene_ = static_cast<long>(n);
  lost_frames_ = 0;
}

void Runtime::stop_tracking() {
  if (!tracked_.active) return;
  tracked_.active = false;
  if (tracked_scene_ >= 0) {
    // Put down where it was last seen, with the label it has now (the DBN's correction included).
    SceneObject& o = scene_.objects[static_cast<std::size_t>(tracked_scene_)];
    for (int a = 0; a < 3; ++a) o.top[a] += tracked_.position[a] - o.centroid[a];
    std::copy(tracked_.position, tracked_.position + 3, o.centroid);
    o.label = tracked_.label;
    o.p = tracked_.p;
    scene_.p[static_cast<std::size_t>(tracked_scene_)] = tracked_p_;
    released_scene_ = tracked_scene_;
  }
  tracked_scene_ = -1;
}

std::size_t Runtime::gather_track_points() {
  // The pixels of the cube of half size w around the object's last position, back-projected.
  const hal::Intrinsics& k = config_.kinect.rgb;
  const float w = config_.perception.track_window_m;
  const float* c = tracked_.position;
  const float z0 = std::max(c[2] - w, 0.3f), z1 = c[2] + w;
  const auto u_of = [&](float x, float z) { return static_cast<long>(k.fx * x / z + k.cx); };
  const auto v_of = [&](float y, float z) { return static_cast<long>(k.fy * y / z + k.cy); };
  const long u0 = std::clamp(std::min(u_of(c[0] - w, z0), u_of(c[0] - w, z1)), 0L, static_cast<long>(hal::kWidth) - 1);
  const long u1 = std::clamp(std::max(u_of(c[0] + w, z0), u_of(c[0] + w, z1)), 0L, static_cast<long>(hal::kWidth) - 1);
  const long v0 = std::clamp(std::min(v_of(c[1] - w, z0), v_of(c[1] - w, z1)), 0L, static_cast<long>(hal::kHeight) - 1);
  const long v1 = std::clamp(std::max(v_of(c[1] + w, z0), v_of(c[1] + w, z1)), 0L, static_cast<long>(hal::kHeight) - 1);
  const long stride = static_cast<long>(config_.perception.track_stride);
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  std::size_t n = 0;
  float* out = track_points_.data();
  for (long v = v0; v <= v1; v += stride) {
    const std::uint16_t* row = frame_.depth_mm + static_cast<std::size_t>(v) * hal::kWidth;
    for (long u = u0; u <= u1; u += stride) {
      const float z = static_cast<float>(row[u]) * 0.001f;
      if (!(z >= z0 && z <= z1)) continue;
      out[3 * n] = (static_cast<float>(u) - static_cast<float>(k.cx)) * z * ifx;
      out[3 * n + 1] = (static_cast<float>(v) - static_cast<float>(k.cy)) * z * ify;
      out[3 * n + 2] = z;
      ++n;
    }
  }
  return n;
}

void Runtime::stage_track() {
  if (!frame_ok_ || !tracked_.active) return;
  const std::size_t n = gather_track_points();
  objects::TrackEstimate e;
  if (tracker_->step(track_points_.data(), n, hand_ok_ ? hand_ : nullptr, e) != Status::kOk) {
    stop_tracking();
    return;
  }
  std::copy(e.position, e.position + 3, tracked_.position);
  HandRow& row = hand_ring_[frame_.number % kHandRing];
  if (row.frame == frame_.number) {
    row.object_ok = !e.lost;
    std::copy(e.position, e.position + 3, row.object);
  }
  lost_frames_ = e.lost ? lost_frames_ + 1 : 0;
  emit_tracked_event(e);
  if (lost_frames_ > 15) stop_tracking();  // half a second without the object: it is not in the hand
}

void Runtime::emit_tracked_event(const objects::TrackEstimate& e) {
  begin_frame_event("tracked");
  w_->key("label");
  write_object(tracked_.label);
  w_->key("p");
  w_->number(rounded(tracked_.p));
  w_->key("position");
  write_metres(e.position[0], e.position[1], e.position[2]);
  w_->key("score");
  w_->number(rounded(e.score));
  w_->key("lost");
  w_->boolean(e.lost);
  if (truth_ok_ && truth_.in_hand >= 0) {
    w_->key("truth");
    w_->string(hal_.truth->object_name(static_cast<std::size_t>(truth_.in_hand)));
  }
  emit();
}

// --- task: the observation of a spotted gesture into the DBN ----------------------------------------------

// How far `p` is from a hand at `a` reaching along the unit vector `u` for `length` metres: its distance to
// that segment, plus half the way along it (of two objects in line, the nearer one is reached).
float reach_cost(const float* p, const float* a, const float* u, float length) {
  const float d[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const float t = std::clamp(d[0] * u[0] + d[1] * u[1] + d[2] * u[2], 0.0f, length);
  return segment_distance(p, a, u, length) + 0.5f * t;
}

bool Runtime::farthest_stretch(std::uint64_t from, std::uint64_t to, std::uint64_t& at) const {
  // The grasp (or the put-down) is where the arm is stretched out farthest during the gesture: the frame
  // with the hand farthest from the torso.
  if (to >= from + kHandRing) from = to - kHandRing + 1;
  float farthest = -1;
  for (std::uint64_t f = from; f <= to; ++f) {
    const HandRow& h = hand_ring_[f % kHandRing];
    if (h.frame != f || !h.ok || !h.torso_ok) continue;
    const float d = distance(h.p, h.torso);
    if (d > farthest) {
      farthest = d;
      at = f;
    }
  }
  return farthest >= 0;
}

long Runtime::reached_object(std::uint64_t from, std::uint64_t to, std::uint64_t& at) const {
  // Around the arm's farthest stretch (0.7 s), the object whose top comes nearest to the hand's reach, the
  // segment from the hand onwards along the forearm (the fingers), the nearer of two in line preferred.
  if (!farthest_stretch(from, to, at)) return -1;
  // Around it (the hand stretches out over the object, then down to it): from 0.2 s before to 0.5 s after.
  const std::uint64_t f0 = at > from + 6 ? at - 6 : from, f1 = std::min(at + 15, to);
  long best_n = -1;
  float best = config_.perception.grasp_radius_m;
  for (std::uint64_t f = f0; f <= f1; ++f) {
    const HandRow& h = hand_ring_[f % kHandRing];
    if (h.frame != f || !h.ok) continue;
    for (std::size_t n = 0; n < scene_.count; ++n) {
      if (scene_.template_count[n] == 0) continue;
      // A hand takes an object from above: its top is what the hand comes to.
      const float d = reach_cost(scene_.objects[n].top, h.p, h.u, h.u_ok ? config_.perception.reach_m : 0.0f);
      if (d < best) {
        best = d;
        best_n = static_cast<long>(n);
        at = f;
      }
    }
  }
  return best_n;
}

void Runtime::stage_task() {
  if (release_seen_) {
    release_seen_ = false;
    // Before the gesture waiting to be observed, if one is: the put-down came before it.
    const std::uint64_t before = has_pending_ ? std::min(frame_.number, pending_.start_frame) : frame_.number;
    if (release_action_ >= 0 && hand_full()) infer_release(before, put_down_at_);
  }
  if (!has_pending_) return;
  has_pending_ = false;
  const actions::GestureEvent& e = pending_;
  const dbn::TaskModel& m = *model_;
  dbn::Evidence ev;
  ev.reset(m.objects(), m.actions());
  // The action: the spotter's n-best over the gestures the DBN knows, renormalised.
  double sum = 0;
  for (std::size_t k = 0; k < e.count; ++k) {
    const std::size_t g = e.nbest[k].gesture;
    const long a = g < gesture_action_.size() ? gesture_action_[g] : -1;
    if (a >= 0) {
      ev.action[static_cast<std::size_t>(a)] += e.nbest[k].p;
      sum += e.nbest[k].p;
    }
  }
  if (sum > 0) {
    for (std::size_t a = 0; a < ev.actions; ++a) ev.action[a] /= sum;
  } else {
    ev.set_action(gesture_action_[static_cast<std::size_t>(e.gesture)]);
  }
  // The object: for a take, the table object the hand came nearest to during the gesture, which the
  // tracker then follows from there (moved with the hand since); otherwise the object in the hand, else
  // the nearest one the hand reached.
  const long take = take_action_;
  const long action = gesture_action_[static_cast<std::size_t>(e.gesture)];
  const ObjectRow* row = nullptr;
  // A take is of a free hand: whatever was still followed or held was put down, its release missed by the
  // spotter (a release with nearly no motion). The release is inferred and observed first, with the object
  // the hand held, over the frames since the last observation.
  const long release = release_action_;
  if (action == take && release >= 0 && hand_full()) infer_release(e.start_frame, nullptr);
  if (action == take) {
    stop_tracking();
    holding_ = false;
    held_checked_ = false;  // a new hold: its rest may be checked again
    cancel_rest_check();    // and no check of the old one may answer for it
  }
  // Pouring and cutting are done with the object in the hand: without one followed, the object is unknown
  // (the DBN's prediction corrects it), never the table object the tool works on.
  if (action == take || (action == release && !tracked_.active && !holding_)) {
    std::uint64_t grasp_frame = 0;
    const long n = reached_object(e.start_frame, e.end_frame, grasp_frame);
    if (n >= 0 && action == take) {
      const HandRow& then = hand_ring_[grasp_frame % kHandRing];
      float shift[3] = {0, 0, 0};
      if (hand_ok_) {
        for (int a = 0; a < 3; ++a) shift[a] = hand_[a] - then.p[a];
      }
      start_tracking(static_cast<std::size_t>(n), shift);
    }
    if (n >= 0) row = &scene_.p[static_cast<std::size_t>(n)];
  }
  if (tracked_.active) {
    row = &tracked_p_;
  } else if (holding_ && action != take) {
    row = &held_p_;  // held, not followed: the label the DBN gave it
  }
  set_object_evidence(ev, row);
  observe(ev, e.start_frame, e.end_frame, false);
}

void Runtime::cancel_rest_check() { check_held_ = seg_check_held_ = release_seen_ = false; }

// A release the spotter missed, observed over the frames since the last observation up to `before`: the
// action `release` for certain, the object the hand held.
void Runtime::infer_release(std::uint64_t before, const float* put_down) {
  dbn::Evidence evidence;
  evidence.reset(model_->objects(), model_->actions());
  evidence.set_action(release_action_);
  set_object_evidence(evidence, tracked_.active ? &tracked_p_ : &held_p_);
  const std::uint64_t from = std::min(last_observed_end_ + 1, before);
  observe(evidence, from, std::max(from, before > 0 ? before - 1 : 0), true, put_down);
}

void Runtime::observe(const dbn::Evidence& ev, std::uint64_t start, std::uint64_t end, bool inferred,
                      const float* put_down) {
  const dbn::TaskModel& m = *model_;
  const long release = release_action_;
  ++obs_.observations;
  obs_.inferred += inferred;
  last_observed_end_ = std::max(last_observed_end_, end);
  const long top_action = ev.top_action(), top_object = ev.top_object();
  begin_frame_event("observation");
  w_->key("perception");
  w_->string("real");
  w_->key("source");
  w_->string(inferred ? "inferred" : "gesture");
  w_->key("action");
  w_->string(top_action >= 0 ? std::string_view(m.action_names[static_cast<std::size_t>(top_action)]) : "unknown");
  w_->key("object");
  w_->string(top_object >= 0 ? std::string_view(m.object_names[static_cast<std::size_t>(top_object)]) : "unknown");
  w_->key("start_frame");
  w_->integer(static_cast<long long>(start));
  w_->key("end_frame");
  w_->integer(static_cast<long long>(end));
  // The truth, when the HAL has one: the true gesture of the frames the detection spans (start to end)
  // that has the observed action, else the one at its middle frame. As issue 5 counts a detection: it overlaps the true gesture and has its label.
  TruthRow t = truth_ring_[((start + end) / 2) % kTruthRing];
  const std::uint64_t first = end >= start + kTruthRing ? end - kTruthRing + 1 : start;
  for (std::uint64_t f = first; f <= end; ++f) {
    const TruthRow& r = truth_ring_[f % kTruthRing];
    if (r.frame == f && r.gesture >= 0 &&
        action_map_[static_cast<std::size_t>(r.gesture)] == top_action) {
      t = r;
      break;
    }
  }
  bool scored = false;
  long true_action = -1, true_object = -1;
  if (t.frame != ~0ull && hal_.truth) {
    scored = true;
    true_action = action_map_[static_cast<std::size_t>(t.gesture)];
    true_object =
        t.object >= 0 && static_cast<std::size_t>(t.object) < object_map_.size()
            ? object_map_[static_cast<std::size_t>(t.object)]
            : -1;
    const bool action_ok = true_action >= 0 && true_action == top_action;
    const bool object_ok = true_object >= 0 && true_object == top_object;
    ++obs_.scored;
    obs_.action_correct += action_ok;
    obs_.object_correct += object_ok;
    obs_.correct += action_ok && object_ok;
    w_->key("truth");
    w_->begin_object();
    w_->key("action");
    w_->string(hal::kGestureNames[static_cast<std::size_t>(t.gesture)]);
    w_->key("object");
    if (t.object >= 0) w_->string(hal_.truth->object_name(static_cast<std::size_t>(t.object)));
    else w_->null();
    w_->end_object();
    w_->key("correct");
    w_->boolean(action_ok && object_ok);
  }
  emit();
  step_dbn(ev);
  const dbn::StepReport& r = last_report_;
  if (scored && r.accepted) {
    // The same observation after the DBN's correction (the step event's `corrected`).
    obs_.corrected_correct += r.corrected_action.label == true_action && r.corrected_object.label == true_object &&
                              true_action >= 0 && true_object >= 0;
  }
  if (r.accepted && r.corrected_object.label >= 0 && r.corrected_object.label != top_object) ++obs_.corrections;
  if (r.accepted && r.corrected_object.label >= 0) {
    ObjectRow corrected{};
    const auto& c = recognizer_->corrected_objects();
    for (std::size_t o = 0; o < m.objects() && o < c.size(); ++o) corrected[o] = c[o];
    if (tracked_.active) {
      // The corrected object replaces the tracked object's label (the paper's feedback).
      tracked_p_ = corrected;
      tracked_.label = r.corrected_object.label;
      tracked_.p = static_cast<float>(r.corrected_object.p);
    }
    if ((take_action_ >= 0 && top_action == take_action_) || holding_) {
      // The hand holds what the DBN made of it, whether or not the tracker follows it.
      held_p_ = corrected;
      holding_ = true;
    }
  }
  // The corrected action is fed back too: a release the spotter took for a cut (the board's) still frees the
  // hand.
  const long done = r.accepted && r.corrected_action.label >= 0 ? r.corrected_action.label : top_action;
  if (release >= 0 && done == release) {
    holding_ = false;
    cancel_rest_check();  // the hand is free: nothing left to check
    if (!tracked_.active) return;
    // Put down where it was seen on the table, or else where it was at the arm's farthest stretch of the
    // release, not where the tracker, pulled by the hand going back to rest, has it now.
    std::uint64_t at = 0;
    if (put_down) {
      std::copy(put_down, put_down + 3, tracked_.position);
    } else if (farthest_stretch(start, end, at) && hand_ring_[at % kHandRing].object_ok) {
      std::copy(hand_ring_[at % kHandRing].object, hand_ring_[at % kHandRing].object + 3, tracked_.position);
    }
    stop_tracking();
  }
}

}  // namespace taskrec::loop

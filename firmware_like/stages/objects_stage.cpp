#include "firmware_like/stages/objects_stage.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "algo/dbn/task_model.hpp"
#include "algo/objects/depth_to_points.hpp"
#include "firmware_like/io/model_config.hpp"
#include "firmware_like/io/objects_model_io.hpp"

namespace taskrec::loop {

bool ObjectsStage::init(const StageContext& ctx, const std::string& path, std::string& error) {
  ctx_ = ctx;
  const io::PerceptionSettings& ps = ctx.config->perception;
  auto om = std::make_unique<objects::ObjectModel>();
  if (!io::load_objects_model(path, *om, error)) return false;
  svm_to_model_.assign(om->classes, -1);
  for (std::size_t c = 0; c < om->classes; ++c) {
    if (ctx.model) svm_to_model_[c] = io::find_name(ctx.model->object_names, om->names[c]);
  }
  const objects::SegmenterConfig sc = io::segmenter_config(ps);
  if (objects::Segmenter::validate(sc) != Status::kOk) {
    error = ctx.config->path + ": perception: the segmentation settings are out of range (voxel, tolerance)";
    return false;
  }
  segmenter_ = std::make_unique<objects::Segmenter>(sc);
  recognizer_ = std::make_unique<objects::ObjectRecognizer>(sc.max_voxels);
  if (recognizer_->configure(*om) != Status::kOk) {
    error = path + ": the object model does not fit the recogniser (capacity or dimensions)";
    return false;
  }
  points_.assign(3 * hal::kPixels, std::numeric_limits<float>::quiet_NaN());
  rgb_.assign(3 * hal::kPixels, 0);
  return true;
}

void ObjectsStage::run(CycleData& c) {
  objects::Segmenter& seg = *segmenter_;
  began_ = false;
  // A new segmentation waits for the recognition of the last one to finish.
  if (!c.frame_ok || !c.segment_requested || c.recognizing) return;
  c.segment_requested = false;
  ++segmentations_;
  const hal::Intrinsics& k = ctx_.config->kinect.rgb;
  const objects::Intrinsics in{static_cast<float>(k.fx), static_cast<float>(k.fy), static_cast<float>(k.cx),
                               static_cast<float>(k.cy)};
  objects::depth_to_points(c.frame.depth_mm, hal::kWidth, hal::kHeight, in, 0.001f, points_.data());
  // A Kinect frame (the device, the simulator, a replay) is an organised image: the plane from a grid of
  // its pixels, followed from the last segmentation while it still fits (Algorithm 1's segment_table on the
  // first cycle only); the next part voxelizes only the points above it and clusters them.
  status_ = seg.organized_plane(points_.data(), hal::kWidth, hal::kHeight, /*track=*/true);
  has_rgb_ = c.frame.has_rgb && c.frame.rgb != nullptr;
  if (has_rgb_) std::copy(c.frame.rgb, c.frame.rgb + 3 * hal::kPixels, rgb_.begin());
  skeleton_ok_ = c.skeleton_ok;
  skeleton_ = c.skeleton;
  frame_ = c.frame.number;
  c.held.segmentation_started();  // a rest check asked for is answered by this segmentation
  began_ = true;  // objects_clusters and objects_person go on with it in the next two cycles
}

void ObjectsStage::voxels_and_clusters(CycleData&) {
  objects::Segmenter& seg = *segmenter_;
  if (status_ == Status::kOk || status_ == Status::kCapacityExceeded) {
    status_ = seg.voxelize_above(points_.data(), hal::kWidth, hal::kHeight);
  }
  if (status_ == Status::kOk || status_ == Status::kCapacityExceeded) status_ = seg.cluster();
}

void ObjectsStage::colours_and_person(CycleData& c) {
  objects::Segmenter& seg = *segmenter_;
  if (status_ != Status::kOk) {
    EventLog& log = *ctx_.log;
    std::snprintf(log.message(), EventLog::kMessageBytes,
                  "frame %llu: segmentation: %s (points or voxels dropped, counted)",
                  static_cast<unsigned long long>(frame_), to_string(status_));
    log.fault(Fault::kPerception, to_string(status_), log.message(), c.cycle, c.time_us);
  }
  recognizer_->gather_organized(points_.data(), has_rgb_ ? rgb_.data() : nullptr, hal::kWidth, hal::kHeight, seg);
  // The clusters that are the person (an arm reaching over the table joins the body, a hand resting on the
  // table is a cluster of its own), decided with the segmented frame's joints: they are not objects.
  const bool skeleton = skeleton_ok_ && skeleton_.tracked;
  for (std::size_t k = 0; k < seg.cluster_count(); ++k) {
    person_[k] = skeleton && scene::is_person(seg.cluster_at(k), recognizer_->cluster_points(k),
                                              recognizer_->cluster_size(k), seg.plane(), skeleton_);
  }
  c.recognizing = true;
  c.segmented = true;
}

void RecognizeStage::init(const StageContext& ctx, ObjectsStage& objects) {
  ctx_ = ctx;
  objects_ = &objects;
}

// Describes and classifies up to `perception.recognize_per_cycle` clusters of the last segmentation per
// cycle, so that no cycle carries a whole scene's recognition; the new scene replaces the old one when all
// are done (the `objects` event).
void RecognizeStage::run(CycleData& c) {
  if (!c.recognizing) return;
  if (c.segmented) {
    // From the next cycle: this one carried the colours and the person test.
    c.segmented = false;
    next_cluster_ = 0;
    staged_->clear();
    return;
  }
  const objects::Segmenter& seg = *objects_->segmenter_;
  objects::ObjectRecognizer& rec = *objects_->recognizer_;
  const std::vector<long>& svm_to_model = objects_->svm_to_model_;
  scene::Scene& staged = *staged_;
  const std::size_t n_objects = ctx_.model ? ctx_.model->objects() : 0;
  std::array<float, objects::kDescriptorLength> descriptor{};
  std::array<objects::ClassProbability, capacity::kMaxObjectClasses> best{};
  for (std::size_t done = 0; next_cluster_ < seg.cluster_count() && done < ctx_.config->perception.recognize_per_cycle;
       ++next_cluster_) {
    const std::size_t k = next_cluster_;
    if (objects_->person_[k]) continue;
    ++done;
    const objects::Cluster& cl = seg.cluster_at(k);
    const float* pts = rec.cluster_points(k);
    const std::size_t count = rec.cluster_size(k);
    // Objects stand on the table: a cluster whose lowest point floats above it is a piece of an arm.
    if (!scene::stands_on_table(pts, count, seg.plane())) continue;
    if (rec.describe(k, descriptor.data()) != Status::kOk) continue;
    if (rec.classify(descriptor.data(), best.data(), 1) != Status::kOk) continue;
    scene::TableObject* t = staged.emplace_back();
    if (!t) break;  // cannot happen: the scene holds as many objects as the segmenter clusters
    scene::SceneObject& o = t->object;
    const bool known = rec.known();
    o.centroid = rec.centre(k, known ? best[0].label : -1);
    o.min = cl.min;
    o.max = cl.max;
    o.points = cl.points;
    t->p.fill(0.0);
    const float* prob = rec.probabilities();
    for (std::size_t j = 0; j < svm_to_model.size(); ++j) {
      if (svm_to_model[j] >= 0 && static_cast<std::size_t>(svm_to_model[j]) < n_objects) {
        t->p[static_cast<std::size_t>(svm_to_model[j])] += prob[j];
      }
    }
    double p = 0;
    o.label = scene::argmax(t->p.data(), n_objects, p);
    o.p = static_cast<float>(p);
    if (!known && n_objects > 0) {
      // None of the taught objects (farther from every support vector than the model's unknown_distance):
      // uniform evidence, as the paper gives an object it cannot tell, and `unknown` in the events.
      for (std::size_t j = 0; j < n_objects; ++j) t->p[j] = 1.0 / static_cast<double>(n_objects);
      o.label = -1;
      o.p = 0;
      o.unknown = true;
    }
    scene::shape_of(pts, count, o.centroid, t->shape);
    o.top = scene::top_of(pts, count, seg.plane(), o.centroid);
  }
  if (next_cluster_ < seg.cluster_count()) return;
  publish(c);
}

void RecognizeStage::publish(CycleData& c) {
  const objects::Segmenter& seg = *objects_->segmenter_;
  scene::Scene& staged = *staged_;
  // Object permanence: the objects the person hides are still there.
  scene::PersonBoxes person;
  for (std::size_t k = 0; k < seg.cluster_count(); ++k) {
    if (objects_->person_[k]) person.push_back({seg.cluster_at(k).min, seg.cluster_at(k).max});
  }
  bool fits = true;
  scene::keep_hidden(c.scene, c.tracked.scene_index, person, staged, fits);
  if (!fits) {
    ctx_.log->fault(Fault::kPerception, "capacity_exceeded", "scene: more objects than kMaxClusters, hidden ones dropped",
                    c.cycle, c.time_us);
  }
  // The check of a resting hand: is the object it is thought to hold on the table, at a new place, away from
  // the hand (as it was in the segmented frame)? Then it was put down.
  if (c.held.checking()) {
    const scene::ObjectRow& held = c.tracked.active ? c.tracked.row : c.held.row();
    double p_held = 0;
    const long label = scene::argmax(held.data(), ctx_.model ? ctx_.model->objects() : 0, p_held);
    const hal::Skeleton& sk = objects_->skeleton_;
    const auto& rh = sk[hal::Joint::kRightHand];
    const bool hand_known = objects_->skeleton_ok_ && sk.tracked && rh.confidence > 0;
    const Vec3 hand = rh.position();
    Vec3 at;
    const bool found = c.hand_full() && scene::find_put_down(staged, c.scene, c.tracked.scene_index,
                                                              label, hand_known ? &hand : nullptr, at);
    c.held.answered(found, at);
  }
  // Publish: the scene is renumbered; the carried object keeps its own row.
  c.recognizing = false;
  c.scene = staged;
  if (c.tracked.active) c.tracked.scene_index = -1;
  events::ObjectsEvent e;
  e.cycle = c.cycle;
  e.frame = c.frame.number;
  const objects::Plane& pl = seg.plane();
  e.plane_found = pl.found;
  e.plane[0] = pl.a;
  e.plane[1] = pl.b;
  e.plane[2] = pl.c;
  e.plane[3] = pl.d;
  e.clusters = seg.cluster_count();
  for (std::size_t n = 0; n < c.scene.size(); ++n) {
    const scene::SceneObject& o = c.scene[n].object;
    events::ObjectsEventObject& eo = event_objects_[n];
    eo.label = o.unknown ? "unknown"
               : o.label >= 0 && ctx_.model ? ctx_.model->object_names[static_cast<std::size_t>(o.label)].c_str()
                                            : nullptr;
    eo.p = o.p;
    eo.points = o.points;
    eo.centre = o.centroid;
  }
  e.objects = event_objects_.data();
  e.count = c.scene.size();
  ctx_.log->emit(e);
}

}  // namespace taskrec::loop

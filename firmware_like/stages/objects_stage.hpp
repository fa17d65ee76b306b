#pragma once
// objects: the table's segmentation, on the first cycle, on each recognition signal and for the check of a
// resting hand, over three cycles so that none carries all of it (points and voxels; the plane and the
// clusters; the clusters' colours and which are the person, with the first cycle's colour image and
// skeleton kept for it). recognize: the descriptor and the SVM of a few clusters a cycle from the cycle
// after; the complete scene (with the objects the person hides) replaces the old one: the `objects` event.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"

namespace taskrec::loop {

class ObjectsStage final : public Stage {
 public:
  // Loads the object model (`path`) and the segmentation settings. false with `error` naming the file.
  bool init(const StageContext& ctx, const std::string& path, std::string& error);
  // The first part, when a segmentation is requested: points and voxels (began() then true).
  void run(CycleData& c) override;
  bool began() const override { return began_; }
  // Segmentations begun so far.
  std::size_t segmentations() const { return segmentations_; }
  void report(events::JsonWriter& w) const override {
    w.key("segmentations");
    w.integer(static_cast<long long>(segmentations_));
  }
  // The second part (objects_clusters, the cycle after): the voxels above the table plane and the clusters.
  void voxels_and_clusters(CycleData& c);
  // The third (objects_person, two cycles after): the clusters' colours and which are the person.
  void colours_and_person(CycleData& c);

 private:
  friend class RecognizeStage;
  StageContext ctx_;
  std::unique_ptr<objects::Segmenter> segmenter_;
  std::unique_ptr<objects::ObjectRecognizer> recognizer_;
  std::vector<long> svm_to_model_;  // SVM class -> model object
  std::vector<float> points_;       // the frame's organised cloud, 3 per pixel
  bool began_ = false;
  std::size_t segmentations_ = 0;
  // The segmented frame, kept for the cycles after the first: its colours, skeleton and number.
  std::vector<std::uint8_t> rgb_;
  bool has_rgb_ = false, skeleton_ok_ = false;
  hal::Skeleton skeleton_{};
  std::uint64_t frame_ = 0;
  Status status_ = Status::kOk;
  std::array<bool, capacity::kMaxClusters> person_{};  // the clusters that are the person
};

// objects_clusters and objects_person: the segmentation's second and third parts, the scheduler's continuations
// of `objects` (`after: objects`, offset 1 and 2 in the stage table).
class ObjectsClustersStage final : public Stage {
 public:
  void init(ObjectsStage& objects) { objects_ = &objects; }
  void run(CycleData& c) override { objects_->voxels_and_clusters(c); }

 private:
  ObjectsStage* objects_ = nullptr;
};

class ObjectsPersonStage final : public Stage {
 public:
  void init(ObjectsStage& objects) { objects_ = &objects; }
  void run(CycleData& c) override { objects_->colours_and_person(c); }

 private:
  ObjectsStage* objects_ = nullptr;
};

class RecognizeStage final : public Stage {
 public:
  void init(const StageContext& ctx, ObjectsStage& objects);
  void run(CycleData& c) override;

 private:
  void publish(CycleData& c);
  StageContext ctx_;
  ObjectsStage* objects_ = nullptr;
  std::size_t next_cluster_ = 0;
  std::unique_ptr<scene::Scene> staged_ = std::make_unique<scene::Scene>();  // the scene being recognised
  std::array<events::ObjectsEventObject, capacity::kMaxClusters> event_objects_{};
};

}  // namespace taskrec::loop

#pragma once
// Object recognition of the clusters of one segmented frame (Algorithm 1's recognition step): each
// cluster's downsampled points get the mean colour of the input points in their voxel, the VOSCH-style
// descriptor (descriptor.hpp) is computed over them, and the SVM (svm.hpp) gives class probabilities and
// the n best labels, the object evidence of the DBN. The model also gives, per class, where the object's
// centre lies from the centroid of its visible points (learned from simulated views), for the tracker.
//
// Use from the loop (every call after configure() allocates nothing):
//   init:   ObjectRecognizer rec;  rec.configure(model);            // model from load_objects_model()
//   frame:  segmenter.segment(xyz, n);                               // or voxelize / track_plane / cluster
//           rec.gather(xyz, rgb, n, segmenter);                      // colours and points of every cluster
//           for k < segmenter.cluster_count():
//             rec.describe(k, descriptor);                           // kDescriptorLength floats
//             rec.classify(descriptor, nbest, 3);                    // (label, p), most probable first
//             centre = rec.centre(k, nbest[0].label);                // the object's centre estimate
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/objects/descriptor.hpp"
#include "algo/objects/segmenter.hpp"
#include "algo/objects/svm.hpp"
#include "algo/status.hpp"

namespace taskrec::objects {

struct ObjectModel {
  std::size_t classes = 0;
  char names[capacity::kMaxObjectClasses][capacity::kMaxNameLength] = {};
  DescriptorConfig descriptor;
  SvmModel svm;
  // Object centre minus the centroid of its visible points, m, per class: along the horizontal direction
  // of the camera's ray (away from the camera) and along the plane normal (up).
  float centre_forward[capacity::kMaxObjectClasses] = {};
  float centre_up[capacity::kMaxObjectClasses] = {};
};

class ObjectRecognizer {
 public:
  // `max_voxels`: the most voxels of the segmenters it gathers from (their SegmenterConfig::max_voxels);
  // gather() refuses a segmentation with more (kCapacityExceeded).
  explicit ObjectRecognizer(std::size_t max_voxels = capacity::kMaxVoxels);
  // Checks and copies the model (descriptor settings, SVM arrays). kInvalidArgument / kCapacityExceeded:
  // refused; describe() still works, classify() fails.
  Status configure(const ObjectModel& model);
  const ObjectModel& model() const { return model_; }
  const char* name(int label) const {
    return label >= 0 && static_cast<std::size_t>(label) < model_.classes ? model_.names[label] : "none";
  }

  // The colours of the input points (`rgb` 3 bytes per point, may be nullptr) averaged per downsampled
  // point of each cluster, and the clusters' point lists. `xyz`/`count` are the points given to the
  // segmenter this frame.
  Status gather(const float* xyz, const std::uint8_t* rgb, std::size_t count, const Segmenter& segmenter);
  // The descriptor of cluster k (after gather()): kDescriptorLength floats into `out`.
  Status describe(std::size_t k, float* out);
  // SVM probabilities of a descriptor and the n best labels (n <= classes).
  Status classify(const float* descriptor, ClassProbability* best, std::size_t n);
  const float* probabilities() const { return prob_; }
  // The object's centre for cluster k as class `label` (-1: the centroid of the visible points).
  Vec3 centre(std::size_t k, int label) const;

  // Cluster k's downsampled points (3 floats each) and their count, after gather().
  const float* cluster_points(std::size_t k) const { return &points_[3 * begin_[k]]; }
  std::size_t cluster_size(std::size_t k) const { return begin_[k + 1] - begin_[k]; }

 private:
  ObjectModel model_;
  SvmClassifier svm_;
  Descriptor descriptor_;
  const Segmenter* segmenter_ = nullptr;
  std::size_t clusters_ = 0;
  std::vector<float> colour_sum_;          // 3 per downsampled point
  std::vector<std::uint32_t> colour_count_;
  std::vector<float> points_;              // cluster points, grouped by cluster
  std::vector<std::uint8_t> rgb_;
  std::vector<std::uint8_t> mask_;   // gather(): the points above the plane of a chunk, a bit each
  std::vector<std::uint64_t> keys_;  // and their voxel keys
  std::size_t begin_[capacity::kMaxClusters + 1] = {};
  float prob_[capacity::kMaxObjectClasses] = {};
};

}  // namespace taskrec::objects

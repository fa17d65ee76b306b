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

// The pixel stride of the loop's colour gather (gather_organized()), the same in training.
inline constexpr std::size_t kColourStride = 2;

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
  // The same for an organised frame (`width` x `height` points, row-major, a pinhole camera's: x / z and
  // y / z linear in the pixel's column and row), visiting only the pixels of the clusters' image boxes,
  // and of those every `stride`-th column of every `stride`-th row (1 or 2; counted from the frame's
  // corner): the camera's projection is fitted to a grid of the frame's pixels, each cluster's voxels'
  // bounds projected, and the rows of the boxes' union scanned in pixel order. With stride 1 every voxel
  // receives the same points in the same order as with gather(), bit for bit; with 2 a quarter of them
  // (a Kinect sees a 1 cm voxel 5 pixels wide at 1 m, 2.6 at 2 m: nearly every voxel keeps some). A frame the fit
  // does not match (not a pinhole cloud, or a box reaching behind the camera) is scanned whole, at the
  // same stride. kInvalidArgument: a stride other than 1 or 2.
  Status gather_organized(const float* xyz, const std::uint8_t* rgb, std::size_t width, std::size_t height,
                          const Segmenter& segmenter, std::size_t stride = kColourStride);
  // How many input points the last gather looked at (the frame's, or its boxes').
  std::size_t gathered_points() const { return gathered_points_; }
  // The descriptor of cluster k (after gather()): kDescriptorLength floats into `out`.
  Status describe(std::size_t k, float* out);
  // SVM probabilities of a descriptor and the n best labels (n <= classes).
  Status classify(const float* descriptor, ClassProbability* best, std::size_t n);
  const float* probabilities() const { return prob_; }
  // After classify(): whether the descriptor is one of the classes (SvmClassifier::known()), and its
  // distance to the nearest support vector.
  bool known() const { return svm_.known(); }
  float nearest_support_distance() const { return svm_.nearest_support_distance(); }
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
  std::vector<std::uint32_t> missing_;  // gather(): the cluster points that received no colour
  std::vector<std::uint8_t> mask_;   // gather(): the points above the plane of a chunk, a bit each
  std::vector<std::uint64_t> keys_;  // and their voxel keys
  std::size_t begin_[capacity::kMaxClusters + 1] = {};
  std::size_t gathered_points_ = 0;
  // Clusters' points and the colour sums of their voxels zeroed; false (and nothing gathered) when the
  // segmenter holds more voxels than this recogniser was sized for.
  bool begin_gather(const Segmenter& seg);
  // The colours of the input points first .. first + count - 1 into the cluster voxels holding them;
  // `keep` masks each byte of eight points' bits (0xff: all, 0x55: the 1st, 3rd, ..).
  void add_colours(const float* xyz, const std::uint8_t* rgb, std::size_t first, std::size_t count, const Segmenter& seg,
                   unsigned keep = 0xffu);
  void end_gather(const Segmenter& seg);
  float prob_[capacity::kMaxObjectClasses] = {};
};

}  // namespace taskrec::objects

#include "algo/objects/recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace taskrec::objects {

ObjectRecognizer::ObjectRecognizer(std::size_t max_voxels)
    : colour_sum_(3 * max_voxels),
      colour_count_(max_voxels),
      points_(3 * capacity::kMaxObjectVoxels),
      rgb_(3 * capacity::kMaxObjectVoxels),
      mask_(capacity::kVoxelChunk / 8),
      keys_(capacity::kVoxelChunk) {}

Status ObjectRecognizer::configure(const ObjectModel& model) {
  if (model.classes != model.svm.classes) return Status::kInvalidArgument;
  if (Descriptor::validate(model.descriptor) != Status::kOk) return Status::kInvalidArgument;
  if (model.svm.dims != kDescriptorLength) return Status::kInvalidArgument;
  const Status s = svm_.configure(model.svm);
  if (s != Status::kOk) return s;
  model_ = model;
  descriptor_ = Descriptor(model.descriptor);  // the only allocation: at configure, like the SVM's
  return Status::kOk;
}

Status ObjectRecognizer::gather(const float* xyz, const std::uint8_t* rgb, std::size_t count, const Segmenter& seg) {
  const std::size_t n = seg.counts().downsampled_points;
  if (n > colour_count_.size()) {  // a segmenter with more voxels than this recogniser was sized for
    segmenter_ = nullptr;
    clusters_ = 0;
    begin_[0] = 0;
    return Status::kCapacityExceeded;
  }
  segmenter_ = &seg;
  clusters_ = seg.cluster_count();
  // Counting sort of the clusters' points.
  std::size_t size[capacity::kMaxClusters] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = seg.cluster_of(i);
    if (k >= 0) ++size[k];
  }
  begin_[0] = 0;
  for (std::size_t k = 0; k < clusters_; ++k) begin_[k + 1] = begin_[k] + size[k];
  if (clusters_ == 0) return Status::kOk;
  for (std::size_t i = 0; i < n; ++i) {
    if (seg.cluster_of(i) < 0) continue;
    colour_sum_[3 * i] = colour_sum_[3 * i + 1] = colour_sum_[3 * i + 2] = 0;
    colour_count_[i] = 0;
  }
  if (rgb) {
    // Only points above the plane can be in a cluster: the plane test, eight points at a time, saves most
    // voxel lookups, and a run of points in one voxel (neighbouring pixels) looks it up once.
    const float floor = 0.5f * seg.config().plane_distance_m;
    std::uint64_t last_key = ~std::uint64_t{0};
    std::int32_t last_voxel = -1;
    for (std::size_t c = 0; c < count; c += capacity::kVoxelChunk) {
      const std::size_t len = std::min(capacity::kVoxelChunk, count - c);
      if (seg.mask_above(xyz + 3 * c, len, floor, mask_.data(), keys_.data()) == 0) continue;
      for (std::size_t g = 0; g < (len + 7) / 8; ++g) {
        for (unsigned bits = mask_[g]; bits; bits &= bits - 1) {
          const std::size_t j = 8 * g + static_cast<std::size_t>(__builtin_ctz(bits));
          if (keys_[j] != last_key) {
            last_key = keys_[j];
            last_voxel = seg.voxel_of_key(last_key);
            if (last_voxel >= 0 && seg.cluster_of(static_cast<std::size_t>(last_voxel)) < 0) last_voxel = -1;
          }
          if (last_voxel < 0) continue;
          const auto u = static_cast<std::size_t>(last_voxel);
          const std::size_t i = c + j;
          colour_sum_[3 * u] += rgb[3 * i];
          colour_sum_[3 * u + 1] += rgb[3 * i + 1];
          colour_sum_[3 * u + 2] += rgb[3 * i + 2];
          ++colour_count_[u];
        }
      }
    }
  }
  std::size_t at[capacity::kMaxClusters];
  for (std::size_t k = 0; k < clusters_; ++k) at[k] = begin_[k];
  const float* c = seg.downsampled();
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = seg.cluster_of(i);
    if (k < 0) continue;
    const std::size_t j = at[k]++;
    std::memcpy(&points_[3 * j], c + 3 * i, 3 * sizeof(float));
    const float w = colour_count_[i] ? 1.0f / static_cast<float>(colour_count_[i]) : 0.0f;
    for (int a = 0; a < 3; ++a)
      rgb_[3 * j + static_cast<std::size_t>(a)] =
          static_cast<std::uint8_t>(std::lround(colour_sum_[3 * i + static_cast<std::size_t>(a)] * w));
  }
  return Status::kOk;
}

Status ObjectRecognizer::describe(std::size_t k, float* out) {
  if (k >= clusters_) return Status::kInvalidArgument;
  return descriptor_.compute(cluster_points(k), &rgb_[3 * begin_[k]], cluster_size(k), out);
}

Status ObjectRecognizer::classify(const float* descriptor, ClassProbability* best, std::size_t n) {
  return svm_.classify(descriptor, prob_, best, n);
}

Vec3 ObjectRecognizer::centre(std::size_t k, int label) const {
  Vec3 out;
  if (segmenter_ == nullptr || k >= clusters_) return out;
  const Cluster& c = segmenter_->cluster_at(k);
  for (int a = 0; a < 3; ++a) out[a] = c.centroid[a];
  if (label < 0 || static_cast<std::size_t>(label) >= model_.classes) return out;
  const Plane& pl = segmenter_->plane();
  const Vec3 n{pl.a, pl.b, pl.c};
  const float along = n[0] * c.centroid[0] + n[1] * c.centroid[1] + n[2] * c.centroid[2];
  Vec3 h{c.centroid[0] - along * n[0], c.centroid[1] - along * n[1], c.centroid[2] - along * n[2]};
  const float len = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  if (len > 0)
    for (int a = 0; a < 3; ++a) h[a] /= len;
  for (int a = 0; a < 3; ++a)
    out[a] += model_.centre_forward[label] * h[a] + model_.centre_up[label] * n[a];
  return out;
}

}  // namespace taskrec::objects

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
      missing_(capacity::kMaxObjectVoxels),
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

bool ObjectRecognizer::begin_gather(const Segmenter& seg) {
  gathered_points_ = 0;
  const std::size_t n = seg.counts().downsampled_points;
  if (n > colour_count_.size()) {  // a segmenter with more voxels than this recogniser was sized for
    segmenter_ = nullptr;
    clusters_ = 0;
    begin_[0] = 0;
    return false;
  }
  segmenter_ = &seg;
  clusters_ = seg.cluster_count();
  // The clusters' points grouped by cluster (a counting sort: the clusters know their sizes).
  begin_[0] = 0;
  for (std::size_t k = 0; k < clusters_; ++k) begin_[k + 1] = begin_[k] + seg.cluster_at(k).points;
  for (std::size_t i = 0; i < n && clusters_ > 0; ++i) {
    if (seg.cluster_of(i) < 0) continue;
    colour_sum_[3 * i] = colour_sum_[3 * i + 1] = colour_sum_[3 * i + 2] = 0;
    colour_count_[i] = 0;
  }
  return true;
}

void ObjectRecognizer::add_colours(const float* xyz, const std::uint8_t* rgb, std::size_t first, std::size_t count,
                                   const Segmenter& seg, unsigned keep) {
  // Only points above the plane can be in a cluster: the plane test, eight points at a time, saves most
  // voxel lookups, and a run of points in one voxel (neighbouring pixels) looks it up once.
  gathered_points_ += keep == 0xffu ? count : (count + 1) / 2;
  const float floor = 0.5f * seg.config().plane_distance_m;
  std::uint64_t last_key = ~std::uint64_t{0};
  std::int32_t last_voxel = -1;
  for (std::size_t c = first; c < first + count; c += capacity::kVoxelChunk) {
    const std::size_t len = std::min(capacity::kVoxelChunk, first + count - c);
    if (seg.mask_above(xyz + 3 * c, len, floor, mask_.data(), keys_.data()) == 0) continue;
    for (std::size_t g = 0; g < (len + 7) / 8; ++g) {
      for (unsigned bits = mask_[g] & keep; bits; bits &= bits - 1) {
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

void ObjectRecognizer::end_gather(const Segmenter& seg) {
  const std::size_t n = seg.counts().downsampled_points;
  // A voxel none of whose points was gathered (possible with a pixel stride: a sliver at the object's
  // outline) takes the mean colour of its cluster's gathered points, not black: marked here (its index
  // in the cluster's list), coloured after the pass.
  double sum[capacity::kMaxClusters][3] = {};
  std::uint32_t gathered[capacity::kMaxClusters] = {};
  std::size_t at[capacity::kMaxClusters];
  for (std::size_t k = 0; k < clusters_; ++k) at[k] = begin_[k];
  const float* c = seg.downsampled();
  std::size_t uncoloured = 0;
  for (std::size_t i = 0; i < n && clusters_ > 0; ++i) {
    const std::int32_t k = seg.cluster_of(i);
    if (k < 0 || at[k] == begin_[k + 1]) continue;  // (a cluster never holds more points than its size)
    const std::size_t j = at[k]++;
    std::memcpy(&points_[3 * j], c + 3 * i, 3 * sizeof(float));
    const std::uint32_t count = colour_count_[i];
    if (count == 0) {
      missing_[uncoloured++] = static_cast<std::uint32_t>(j);
      continue;
    }
    const float w = 1.0f / static_cast<float>(count);
    for (std::size_t a = 0; a < 3; ++a) {
      const float s = colour_sum_[3 * i + a];
      sum[k][a] += s;
      rgb_[3 * j + a] = static_cast<std::uint8_t>(s * w + 0.5f);  // rounded: the mean is in [0, 255]
    }
    gathered[k] += count;
  }
  for (std::size_t m = 0; m < uncoloured; ++m) {
    const std::size_t j = missing_[m];
    std::size_t k = 0;
    while (j >= begin_[k + 1]) ++k;
    for (std::size_t a = 0; a < 3; ++a)
      rgb_[3 * j + a] = gathered[k] ? static_cast<std::uint8_t>(sum[k][a] / gathered[k] + 0.5) : 0;
  }
}

Status ObjectRecognizer::gather(const float* xyz, const std::uint8_t* rgb, std::size_t count, const Segmenter& seg) {
  if (!begin_gather(seg)) return Status::kCapacityExceeded;
  if (clusters_ == 0) return Status::kOk;
  if (rgb) add_colours(xyz, rgb, 0, count, seg);
  end_gather(seg);
  return Status::kOk;
}

namespace {

// column = a x / z + b (and row = a y / z + b) fitted by least squares to a grid of the frame's pixels;
// false when fewer than two columns (rows) have a point or a sample is off the line by more than a
// twentieth of a pixel: then the frame is not a pinhole camera's organised cloud.
struct Projection {
  double au = 0, bu = 0, av = 0, bv = 0;
};

bool fit_line(const double s[5], double& a, double& b) {
  // s: n, sum t, sum t^2, sum p, sum t p
  const double det = s[0] * s[2] - s[1] * s[1];
  if (!(s[0] >= 2 && det > 1e-12 * s[0] * s[0])) return false;
  a = (s[0] * s[4] - s[1] * s[3]) / det;
  b = (s[3] - a * s[1]) / s[0];
  return true;
}

bool fit_projection(const float* xyz, std::size_t width, std::size_t height, Projection& out) {
  // A 16 x 12 grid of a VGA frame: the model has two parameters per axis, and the frame's points are
  // mostly out of the cache here, so each sample costs a memory access.
  const std::size_t step = std::max<std::size_t>(8, width / 16);
  // f(column, row, x / z, y / z) for every sampled pixel with a point in front of the camera.
  const auto each_sample = [&](auto&& f) {
    for (std::size_t v = step / 2; v < height; v += step)
      for (std::size_t u = step / 2; u < width; u += step) {
        const float* p = xyz + 3 * (v * width + u);
        if (!(p[2] > 0)) continue;  // NaN or behind the camera
        if (!f(static_cast<double>(u), static_cast<double>(v), static_cast<double>(p[0]) / p[2],
               static_cast<double>(p[1]) / p[2]))
          return false;
      }
    return true;
  };
  double su[5] = {}, sv[5] = {};
  each_sample([&](double u, double v, double tx, double ty) {
    su[0] += 1, su[1] += tx, su[2] += tx * tx, su[3] += u, su[4] += tx * u;
    sv[0] += 1, sv[1] += ty, sv[2] += ty * ty, sv[3] += v, sv[4] += ty * v;
    return true;
  });
  if (!fit_line(su, out.au, out.bu) || !fit_line(sv, out.av, out.bv)) return false;
  return each_sample([&](double u, double v, double tx, double ty) {
    return std::fabs(out.au * tx + out.bu - u) <= 0.05 && std::fabs(out.av * ty + out.bv - v) <= 0.05;
  });
}

}  // namespace

Status ObjectRecognizer::gather_organized(const float* xyz, const std::uint8_t* rgb, std::size_t width,
                                          std::size_t height, const Segmenter& seg, std::size_t stride) {
  if (stride != 1 && stride != 2) return Status::kInvalidArgument;
  if (!begin_gather(seg)) return Status::kCapacityExceeded;
  if (clusters_ == 0) return Status::kOk;
  if (!rgb) {
    end_gather(seg);
    return Status::kOk;
  }
  // Each cluster's box of pixels: its voxels lie within a voxel (and a millimetre of rounding) of their
  // centroids' bounds, and a box in front of the camera projects inside the hull of its 8 corners.
  Projection pr;
  bool boxes = fit_projection(xyz, width, height, pr);
  std::int64_t box[capacity::kMaxClusters][4];  // first column, last column, first row, last row
  const float grow = seg.config().voxel_m + 0.001f;
  for (std::size_t k = 0; k < clusters_ && boxes; ++k) {
    const Cluster& c = seg.cluster_at(k);
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int corner = 0; corner < 8; ++corner) {
      const double x = (corner & 1 ? c.max.x : c.min.x) + (corner & 1 ? grow : -grow);
      const double y = (corner & 2 ? c.max.y : c.min.y) + (corner & 2 ? grow : -grow);
      const double z = (corner & 4 ? c.max.z : c.min.z) + (corner & 4 ? grow : -grow);
      if (!(z > 0.01)) boxes = false;
      const double u = pr.au * x / z + pr.bu, v = pr.av * y / z + pr.bv;
      lo[0] = std::min(lo[0], u), hi[0] = std::max(hi[0], u);
      lo[1] = std::min(lo[1], v), hi[1] = std::max(hi[1], v);
    }
    const double limit[2] = {static_cast<double>(width) - 1, static_cast<double>(height) - 1};
    for (int a = 0; a < 2 && boxes; ++a) {
      // Two pixels of margin for the fit's rounding; clamped to the frame.
      const double first = std::max(0.0, std::floor(lo[a]) - 2), last = std::min(limit[a], std::ceil(hi[a]) + 2);
      if (!(first <= last)) boxes = false;  // off the frame, or not a number: the fit cannot be trusted
      if (!boxes) break;
      box[k][2 * a] = static_cast<std::int64_t>(first);
      box[k][2 * a + 1] = static_cast<std::int64_t>(last);
    }
  }
  if (!boxes)  // the whole frame
    for (std::size_t k = 0; k < clusters_; ++k)
      box[k][0] = 0, box[k][1] = static_cast<std::int64_t>(width) - 1, box[k][2] = 0,
      box[k][3] = static_cast<std::int64_t>(height) - 1;
  // Row by row, the union of the boxes that cover it, left to right: the points in increasing order.
  std::int64_t span[capacity::kMaxClusters][2];
  const auto step = static_cast<std::int64_t>(stride);
  for (std::int64_t v = 0; v < static_cast<std::int64_t>(height); v += step) {
    std::size_t spans = 0;
    for (std::size_t k = 0; k < clusters_; ++k) {
      if (v < box[k][2] || v > box[k][3]) continue;
      std::size_t at = spans++;  // insertion by first column
      for (; at > 0 && span[at - 1][0] > box[k][0]; --at) span[at][0] = span[at - 1][0], span[at][1] = span[at - 1][1];
      span[at][0] = box[k][0], span[at][1] = box[k][1];
    }
    for (std::size_t i = 0; i < spans;) {
      std::int64_t first = span[i][0], last = span[i][1];
      for (++i; i < spans && span[i][0] <= last + 1; ++i) last = std::max(last, span[i][1]);
      first += first % step;  // the first kept column (an even one at stride 2)
      if (first > last) continue;
      const auto row = static_cast<std::size_t>(v) * width;
      add_colours(xyz, rgb, row + static_cast<std::size_t>(first), static_cast<std::size_t>(last - first + 1), seg,
                  stride == 1 ? 0xffu : 0x55u);
    }
  }
  end_gather(seg);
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

#pragma once
// Table-top segmentation of one point cloud (the paper's segment_table and segment_objects, Algorithm 1):
//   1. voxelize: points inside the workspace crop are averaged per voxel of a fixed grid (PCL's VoxelGrid);
//   2. fit_plane: the table by RANSAC with a seeded generator, refined by least squares;
//   3. cluster: the voxels above the plane, joined when their points are within the tolerance, by
//      connected components over the voxel grid (PCL's EuclideanClusterExtraction on the downsampled
//      cloud, without a k-d tree: the object voxels sorted by key, each finds its forward neighbours by
//      cursors that sweep the sorted list once per neighbour column); clusters smaller than the minimum
//      are dropped.
// Every buffer is allocated by the constructor; the calls per frame allocate nothing and throw nothing.
// A frame without a plane or without objects is an empty result with Status::kOk, not a fault.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/geometry/vec3.hpp"
#include "algo/objects/voxel_hash.hpp"
#include "algo/status.hpp"

namespace taskrec::objects {

struct SegmenterConfig {
  float voxel_m = 0.01f;           // voxel edge, m; [0.002, 0.2]; 1 cm (the issue)
  float plane_distance_m = 0.01f;  // a point within this of the plane is on it, m; (0, 0.2]; 1 cm
  float tolerance_m = 0.02f;       // cluster tolerance, m; (0, 4 voxels]; 2 cm
  std::uint32_t min_cluster_points = 100;  // smaller clusters are dropped, downsampled points; >= 1
  std::uint32_t min_plane_points = 300;    // fewer inliers: no plane, downsampled points; >= 3
  std::uint32_t ransac_iterations = 256;   // plane hypotheses; [1, kMaxRansacIterations]
  std::uint32_t refine_iterations = 2;     // least-squares refits on the inliers; [0, 10]
  float keep_fraction = 0.9f;  // track_plane() keeps the plane while this share of its inliers remains; [0, 1]
  std::uint64_t seed = 0x7461736b72656321ull;  // RANSAC generator seed: the same frame gives the same plane
  float max_height_m = 3.0f;       // points farther above the plane are not objects, m; > plane distance
  // Voxels one frame may hold, [64, kMaxVoxels]: the buffers are sized for it at construction. The default
  // holds any Kinect frame; a user that voxelizes only part of a frame (the organised path's band above a
  // table, in a workspace crop) can size it smaller and save memory. Beyond it points are dropped, counted.
  std::uint32_t max_voxels = static_cast<std::uint32_t>(capacity::kMaxVoxels);
  // The workspace crop in the camera frame, m: points outside are ignored. The default keeps everything a
  // Kinect sees (0.3 to 5 m ahead, +-4 m aside).
  Vec3 crop_min{-4.0f, -4.0f, 0.3f};
  Vec3 crop_max{4.0f, 4.0f, 5.0f};
};

// ax + by + cz + d = 0 with (a, b, c) of unit length, oriented so that the camera (the origin) is on the
// positive side: d > 0, and "above the plane" means a positive signed distance.
struct Plane {
  float a = 0, b = 0, c = 0, d = 0;
  bool found = false;
  std::uint32_t inliers = 0;  // downsampled points within the plane distance
  float distance(const float* p) const { return a * p[0] + b * p[1] + c * p[2] + d; }
  float distance(Vec3 p) const { return a * p.x + b * p.y + c * p.z + d; }
};

struct Cluster {
  std::uint32_t points = 0;  // downsampled points (voxels)
  Vec3 centroid;
  Vec3 min;  // axis-aligned bounds of the downsampled points
  Vec3 max;
};

struct SegmentationCounts {
  std::uint32_t input_points = 0;      // finite points given
  std::uint32_t cropped_points = 0;    // finite points inside the crop (voxelize_above: and the band)
  std::uint32_t dropped_points = 0;    // points whose voxel did not fit in max_voxels
  std::uint32_t downsampled_points = 0;
  std::uint32_t object_voxels = 0;     // voxels above the plane, clustered
  std::uint32_t dropped_object_voxels = 0;  // above the plane, beyond kMaxObjectVoxels
  std::uint32_t small_clusters = 0;    // components below the minimum size, dropped
  std::uint32_t dropped_clusters = 0;  // large enough, beyond kMaxClusters (the smallest go)
  bool plane_kept = false;             // track_plane() kept the previous frame's plane
  std::uint32_t plane_samples = 0;     // organized_plane(): the sampled pixels the plane was fitted to
  std::uint32_t image_edges = 0;       // voxelize_above(): pairs of voxels of neighbouring pixels listed
};

class Segmenter {
 public:
  // Checks ranges and the grid size (the crop must span at most 2^21 voxels per axis).
  static Status validate(const SegmenterConfig& config);

  explicit Segmenter(const SegmenterConfig& config);

  // The three stages, in order; segment() runs them all. `xyz` holds `count` points of 3 floats; NaN
  // points (an organised cloud's holes) are skipped. kInvalidArgument: the configuration did not
  // validate. kCapacityExceeded: points or voxels were dropped (counted); the result is still valid.
  Status voxelize(const float* xyz, std::size_t count);
  Status fit_plane();
  // Algorithm 1's segment_table on the first cycle only: the previous frame's plane is kept while it
  // still fits (at least keep_fraction of its inliers, and min_plane_points, are still within the plane
  // distance), else fit_plane() runs. counts().plane_kept says which happened.
  Status track_plane();
  Status cluster();
  Status segment(const float* xyz, std::size_t count);

  // An organised cloud (`width` x `height` points, row-major, NaN holes: a Kinect frame) in image space,
  // where most of the frame is table and floor that no cluster needs:
  //   organized_plane: the plane from an even grid of the pixels (at most kMaxPlaneSamples of them),
  //     fitted as fit_plane() does, or with `track` the previous frame's plane kept while it still fits
  //     the sample (as track_plane(); plane().inliers then counts sampled pixels);
  //   voxelize_above: only the points that can lie in a voxel above the plane band are voxelized (h
  //     above the plane distance minus the band margin, up to max_height_m plus it), so the downsampled
  //     cloud holds the objects and the table's edge, not the table;
  //   cluster() as for any cloud.
  //   cluster(): the object voxels of neighbouring pixels (left, up) joined when within the tolerance,
  //     instead of every pair of voxels within it (organised Euclidean clustering, Trevor et al. 2013:
  //     two surfaces are one object when they touch in the image without a depth jump).
  // Call them in this order; segment_organized() runs the three. Unorganised clouds (a PCD without
  // WIDTH x HEIGHT organisation) use voxelize / fit_plane / cluster.
  Status organized_plane(const float* xyz, std::size_t width, std::size_t height, bool track = false);
  Status voxelize_above(const float* xyz, std::size_t width, std::size_t height);
  Status segment_organized(const float* xyz, std::size_t width, std::size_t height, bool track = false);

  const SegmenterConfig& config() const { return config_; }
  // The AVX2 kernels (chosen at construction when the CPU has AVX2) off or on again, for comparing the
  // paths: every path computes the same keys and masks, so the results are the same bit for bit.
  void set_avx2(bool on);
  const SegmentationCounts& counts() const { return counts_; }
  // The downsampled cloud, 3 floats per point, counts().downsampled_points of them.
  const float* downsampled() const { return centroid_.data(); }
  const Plane& plane() const { return plane_; }
  std::size_t cluster_count() const { return cluster_count_; }
  const Cluster& cluster_at(std::size_t k) const { return clusters_[k]; }
  // The cluster of downsampled point `i`, or -1 (on the plane, below it, or in a dropped cluster).
  std::int32_t cluster_of(std::size_t i) const { return point_cluster_[i]; }
  // The downsampled point whose voxel holds `p` this frame, or -1 (NaN, outside the crop, or a voxel
  // that was dropped): how the recogniser gives each cluster the colours of its input points.
  std::int32_t voxel_of(const float* p) const;
  // The same for many points: bit j of mask[k] says point 8k + j of the `count` (at most kVoxelChunk) at
  // `xyz` is inside the crop and more than `min_height` above this frame's plane (Plane::distance), and
  // then keys[i] is its voxel key, for voxel_of_key(). Returns how many such points there are. Eight
  // points at a time (AVX2 when the CPU has it): the recogniser's colour gather over a whole frame.
  std::uint32_t mask_above(const float* xyz, std::size_t count, float min_height, std::uint8_t* mask,
                           std::uint64_t* keys) const;
  std::int32_t voxel_of_key(std::uint64_t key) const {
    const std::uint32_t v = active_small_ ? active_small_->find(key) : active_->find(key);
    return v == VoxelHash::kMissing ? -1 : static_cast<std::int32_t>(v);
  }

 private:
  static constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // no voxel key has bit 63 set
  void chunk_keys(const float* p, std::size_t count, std::uint64_t* keys, std::uint32_t& finite,
                  std::uint32_t& cropped) const;
  // The root of object voxel i's component, with path halving; inline, for the clustering's two files.
  std::uint32_t find_root(std::uint32_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void begin_frame();
  // Bit j of mask[k]: point 8k + j of the `count` at `p` is finite, inside the crop and at a distance
  // from the plane band[0..3] in (band[4], band[5]]; keys[i] is the voxel key of each such point i.
  // Returns how many there are; adds the finite ones to `finite`.
  std::uint32_t band_mask(const float* p, std::size_t count, const float* band, std::uint8_t* mask,
                          std::uint64_t* keys, std::uint32_t& finite) const;
  void join_sorted_neighbours(std::uint32_t object_voxels);
  void join_image_neighbours();
  Status fit_plane_to(const float* points, std::uint32_t count);
  Status track_plane_to(const float* points, std::uint32_t count);
  void refine_plane(const float* points, std::uint32_t count, double n[3], double& d, std::uint32_t& inliers) const;

  SegmenterConfig config_;
  Status config_status_;
  float inv_voxel_ = 100.0f;
  Vec3 base_;  // floor(crop_min / voxel) per axis: voxel indices count from there
  bool avx2_ = false;          // the CPU has AVX2: voxelize() computes keys eight points at a time
  // voxelize_above(): how far below the plane distance (in voxels, and in metres) a point is still
  // voxelized. A voxel's points lie within its diagonal of one another, so with the full diagonal
  // (sqrt 3) every point of every voxel above the plane distance would be kept; half a voxel keeps the
  // table's surface noise out and biases the lowest object voxels by a few millimetres at most.
  static constexpr float kBandMargin = 0.5f;
  bool weigh_by_depth_ = false;  // refine_plane(): points weighed by z^2 (organized_plane's pixels)
  float band_margin_ = 0;
  SegmentationCounts counts_;

  // Voxel grid: hash from coordinates to the downsampled point, running sums, then centroids.
  VoxelHash voxels_;
  CompactVoxelHash small_voxels_;  // voxelize_above(): the frame's voxels when they fit
  const VoxelHash* active_ = &voxels_;  // the hash of this frame's voxels, for voxel_of()
  const CompactVoxelHash* active_small_ = nullptr;  // or this one, when set
  std::uint32_t max_voxels_ = 0;        // the buffers' size: config_.max_voxels (64 for invalid settings)
  std::vector<float> sum_;              // 4 per voxel (x, y, z and an unused lane), max_voxels
  std::vector<std::uint32_t> members_;  // points per voxel
  std::vector<std::uint64_t> key_;      // coordinates per voxel
  std::vector<float> centroid_;         // 3 * max_voxels

  Plane plane_;
  Plane previous_plane_;  // the last plane found, for track_plane()
  std::vector<float> score_xyz_;  // fit_plane(): the scoring subsample, x then y then z, kRansacScoringPoints each
  std::vector<float> sample_;     // organized_plane(): the sampled pixels, 3 floats each, kMaxPlaneSamples
  // voxelize_above(): the band mask of a chunk of a row, the voxels of the pixels of two rows, and the
  // pairs of different voxels of neighbouring pixels; edges_valid_ when they are all listed (the frame
  // was organised and no wider than kMaxImageWidth, and at most kMaxImageEdges pairs).
  static constexpr std::uint32_t kNoVoxel = 0xffffffffu;
  struct Edge {
    std::uint32_t a, b;  // downsampled points
  };
  std::vector<std::uint8_t> band_mask_;
  std::vector<std::uint32_t> row_voxel_;  // two rows of pixel voxels (kNoVoxel: none), kRowStride each
  std::vector<std::uint64_t> row_key_;    // their keys
  std::vector<Edge> edges_;
  std::size_t edge_count_ = 0;
  bool edges_valid_ = false;
  std::vector<std::uint32_t> object_of_;  // cluster(): downsampled point -> object voxel, kNoVoxel for none

  // Clustering: voxels above the plane, union-find over them.
  struct SortedVoxel {
    std::int64_t key;      // the voxel's key
    std::uint32_t index;   // its object voxel
    Vec3 centroid;         // its downsampled point
  };
  // The forward neighbours of a voxel in one column (dx, dy): keys from its own plus `first` to its own
  // plus `last`.
  struct NeighbourColumn {
    std::int64_t first = 0, last = 0;
  };
  std::vector<std::uint32_t> object_point_;  // object voxel -> downsampled point
  std::vector<SortedVoxel> sorted_;          // the object voxels in key order, and a sentinel
  std::vector<std::uint32_t> parent_;
  std::vector<std::int32_t> component_;       // root -> component number, -1 for none yet
  std::vector<std::uint32_t> component_size_;
  std::vector<double> component_sum_;         // 3 per component
  std::vector<std::int32_t> component_cluster_;  // component -> kept cluster, -1 for dropped
  std::vector<std::int32_t> point_cluster_;   // max_voxels
  std::vector<std::uint64_t> chunk_key_;  // voxelize(): the keys of a chunk's points, kVoxelChunk
  NeighbourColumn columns_[capacity::kMaxNeighbourColumns];
  std::size_t column_count_ = 0;
  Cluster clusters_[capacity::kMaxClusters];
  std::int32_t cluster_component_[capacity::kMaxClusters] = {};
  std::size_t cluster_count_ = 0;
};

}  // namespace taskrec::objects

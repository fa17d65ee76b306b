#pragma once
// A VOSCH-style descriptor of one object cluster (Kanezaki et al. 2011, "VOSCH: Voxelized Shape and Color
// Histograms for RGB-D"): rotation-invariant, fixed length, computed over a voxel grid of the cluster.
//   shape  (GRSD, Marton et al. 2010): every occupied voxel gets a local surface type from its principal
//          curvatures (the inverse radii of RSD), those of the shape operator fitted by least squares to
//          the change of normal over its neighbours' offsets: plane, cylinder, sphere, edge, noise; then
//          the histogram of the type pairs of 26-adjacent voxels, an empty neighbour counting as the type
//          "empty" (20 bins);
//   colour every voxel's mean colour softly quantised into 14 colours (12 hues of 30 degrees, dark and
//          light grey: hue and saturation do not change with shading), their histogram (14 bins) and the
//          co-occurrence of the colours of 26-adjacent voxels (105 unordered pairs);
//   size   the standard deviations and extents along the principal axes (sorted) and the square root of
//          the occupied area (7 values, metres).
// The voxel grid is laid in the cluster's principal-axes frame (origin at its centroid), and everything
// else is a function of distances, angles between normals, adjacency and colour: a rotation of the cloud
// leaves it unchanged up to rounding, except where two principal axes are (nearly) equal and their order or
// direction in that plane is arbitrary. docs/objects.md says what is kept of VOSCH
// and what is changed. Every buffer is allocated by the constructor; compute() allocates nothing.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/objects/voxel_hash.hpp"
#include "algo/status.hpp"

namespace taskrec::objects {

// Surface types of a voxel (GRSD's classes; kEmpty is free space, a neighbour cell with no points).
enum class SurfaceType : std::uint8_t { kEmpty = 0, kPlane, kCylinder, kSphere, kEdge, kNoise };
inline constexpr std::size_t kSurfaceTypes = 6;
inline constexpr std::size_t kShapeBins = kSurfaceTypes * (kSurfaceTypes + 1) / 2 - 1;  // no (empty, empty)
inline constexpr std::size_t kColours = 14;  // 12 hues, dark, light
inline constexpr std::size_t kColourPairBins = kColours * (kColours + 1) / 2;
inline constexpr std::size_t kSizeValues = 7;
inline constexpr std::size_t kShapeOffset = 0;
inline constexpr std::size_t kColourOffset = kShapeOffset + kShapeBins;
inline constexpr std::size_t kColourPairOffset = kColourOffset + kColours;
inline constexpr std::size_t kSizeOffset = kColourPairOffset + kColourPairBins;
inline constexpr std::size_t kDescriptorLength = kSizeOffset + kSizeValues;  // 146
inline constexpr std::size_t kDarkColour = 12, kLightColour = 13;

// The bin of the unordered pair {a, b} among n symbols (a, b < n): pairs (0,0), (0,1) .. (0,n-1), (1,1) ..
constexpr std::size_t pair_bin(std::size_t a, std::size_t b, std::size_t n) {
  if (a > b) {
    const std::size_t t = a;
    a = b;
    b = t;
  }
  return a * n - (a * (a + 1)) / 2 + a + (b - a);  // rows 0..a-1 hold n, n-1, .. n-a+1 pairs
}

struct DescriptorConfig {
  float voxel_m = 0.01f;        // voxel edge, m; [0.003, 0.05]; 1 cm, the segmentation's grid
  int radius_voxels = 1;        // neighbourhood of the normals and curvatures, voxels; [1, 3]
  std::uint32_t min_neighbours = 5;  // fewer occupied voxels in the neighbourhood: "noise"; >= 3
  float edge_radius_m = 0.018f;      // r_min = 1 / k_max below: an edge or corner, m
  float plane_radius_m = 0.10f;      // r_min above: a plane, m
  float sphere_ratio = 2.5f;         // r_max / r_min = k_max / k_min below: a sphere, above: a cylinder
};

class Descriptor {
 public:
  static Status validate(const DescriptorConfig& config);
  explicit Descriptor(const DescriptorConfig& config = DescriptorConfig{});

  // `count` points of 3 floats (m) with colours `rgb` (3 bytes each, nullptr: no colour, the colour bins
  // stay 0); NaN points are skipped. Writes kDescriptorLength values into `out`. kCapacityExceeded: more
  // than kMaxDescribedVoxels voxels, the rest ignored (out is still written); kInvalidArgument: the
  // configuration did not validate, or no point.
  Status compute(const float* xyz, const std::uint8_t* rgb, std::size_t count, float* out);

  // After compute(): the voxels (centroids in the principal-axes frame) and their surface types.
  std::size_t voxel_count() const { return voxels_; }
  SurfaceType type_of(std::size_t v) const { return static_cast<SurfaceType>(type_[v]); }
  const float* voxel_centroid(std::size_t v) const { return &centroid_[3 * v]; }
  // Its unit normal (0 for noise, either sign) and its principal curvatures |k| (1/m, largest first).
  const float* voxel_normal(std::size_t v) const { return &normal_[3 * v]; }
  float curvature_max(std::size_t v) const { return curvature_[2 * v]; }
  float curvature_min(std::size_t v) const { return curvature_[2 * v + 1]; }

  // The 14 soft colour weights of one mean colour (0-255 per channel); they sum to 1.
  static void colour_weights(const float rgb[3], float w[kColours]);

 private:
  DescriptorConfig config_;
  Status config_status_;
  VoxelHash hash_;
  std::size_t voxels_ = 0;
  std::vector<std::uint64_t> key_;
  std::vector<float> sum_;       // 6 per voxel: x, y, z, r, g, b
  std::vector<std::uint32_t> members_;
  std::vector<float> centroid_;  // 3 per voxel
  std::vector<float> normal_;    // 3 per voxel
  std::vector<float> curvature_; // 2 per voxel: |k| largest and smallest, 1/m (0 for noise)
  // With a neighbourhood radius of 1: each voxel's occupied 26-neighbours in visiting order, their
  // count, and which of them come after it (bit i for the i-th).
  std::vector<std::uint16_t> neighbours_;
  std::vector<std::uint8_t> neighbour_count_;
  std::vector<std::uint32_t> forward_bits_;
  std::vector<std::uint8_t> type_;
  std::vector<float> colour_;    // kColours per voxel
  // The dense lookup: the voxel of every cell of the bounds (kNoVoxel: empty), and each voxel's cell.
  static constexpr std::uint16_t kNoVoxel = 0xffff;
  static_assert(capacity::kMaxDescribedVoxels < kNoVoxel, "voxel indices fit the grid's 16 bits");
  std::vector<std::uint16_t> grid_;
  std::vector<std::uint32_t> cell_;
  // Neighbour offsets in visiting order: the (2r+1)^3 cube and the 26 adjacent cells, as key
  // differences and as grid index differences; whether an adjacent cell comes after the voxel.
  static constexpr std::size_t kMaxCube = 7 * 7 * 7;
  std::uint64_t cube_key_[kMaxCube] = {};
  // The dense grid's occupancy by column (bit z of the column of cells (x, y, *)), each voxel's column
  // and z, for visiting only the occupied cells of a neighbourhood.
  std::vector<std::uint64_t> column_;
  std::vector<std::uint32_t> column_of_;
  std::vector<std::uint8_t> z_of_;
  // Each voxel's colours of non-zero weight, in increasing order (a soft colour has at most four).
  static constexpr std::size_t kMaxUsedColours = kColours;
  std::vector<std::uint8_t> used_;
  std::vector<std::uint8_t> used_count_;
  std::uint64_t adjacent_key_[26] = {};
  bool adjacent_forward_[26] = {};

  template <typename Lookup>
  Status describe_voxels(const Lookup& find, bool colour, float* out);
};

}  // namespace taskrec::objects

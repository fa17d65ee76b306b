#include "algo/objects/descriptor.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "algo/geometry/vec3.hpp"
#include "algo/objects/surface.hpp"

namespace taskrec::objects {

namespace {

// Keys: floor(p / voxel) + 2^20 per axis, packed as the segmenter's (21 bits each); the offset keeps
// every coordinate of a Kinect frame (+-10 km at 1 cm) non-negative, and neighbour keys are key sums.
constexpr std::int64_t kKeyBias = std::int64_t{1} << 20;

std::uint64_t offset_key(int dx, int dy, int dz) {
  return (static_cast<std::uint64_t>(static_cast<std::int64_t>(dx)) << (2 * kVoxelAxisBits)) +
         (static_cast<std::uint64_t>(static_cast<std::int64_t>(dy)) << kVoxelAxisBits) +
         static_cast<std::uint64_t>(static_cast<std::int64_t>(dz));
}

float clamp01(float v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }

// A voxel's neighbour `o` (an index into the cube of offsets, or into the 26 adjacent cells): its index,
// or VoxelHash::kMissing for an empty cell. Through the dense grid: one read at the voxel's cell plus
// the offset's.
struct DenseLookup {
  const std::uint16_t* grid;
  const std::uint32_t* cell;
  // Occupancy by column: bit z of column[x * side_y + y] is cell (x, y, z); each voxel's column and z.
  const std::uint64_t* column;
  const std::uint32_t* column_of;
  const std::uint8_t* z_of;
  std::int64_t side_y, side_z;
  int r;
  // f(u, forward) for every occupied cell of the 26 around voxel v, in the order dx, dy, dz ascending;
  // forward: the cell comes after v in that order.
  template <typename F>
  void adjacent(std::uint32_t v, F&& f) const {
    const std::int64_t z = z_of[v];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const std::int64_t c = static_cast<std::int64_t>(column_of[v]) + dx * side_y + dy;
        for (std::uint64_t bits = (column[c] >> (z - 1)) & 7u; bits; bits &= bits - 1) {
          const int dz = __builtin_ctzll(bits) - 1;
          if (dx == 0 && dy == 0 && dz == 0) continue;
          f(static_cast<std::uint32_t>(grid[c * side_z + z + dz]), dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0))));
        }
      }
  }
  // f(u) for every occupied cell of the (2r+1)^3 cube around voxel v, in the order dx, dy, dz ascending
  // (the hash lookup's order): the empty cells, most of the cube, cost nothing but a bit test.
  template <typename F>
  void cube(std::uint32_t v, F&& f) const {
    const std::int64_t z = z_of[v];
    const std::uint64_t window = (std::uint64_t{1} << (2 * r + 1)) - 1;
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy) {
        const std::int64_t c = static_cast<std::int64_t>(column_of[v]) + dx * side_y + dy;
        for (std::uint64_t bits = (column[c] >> (z - r)) & window; bits; bits &= bits - 1) {
          const std::int64_t cz = z - r + __builtin_ctzll(bits);
          f(static_cast<std::uint32_t>(grid[c * side_z + cz]));
        }
      }
  }
};

// The same through the hash of voxel keys.
struct HashLookup {
  const VoxelHash* hash;
  const std::uint64_t* key;
  const std::uint64_t* cube_keys;
  std::size_t cube_size;
  const std::uint64_t* adjacent_keys;
  const bool* adjacent_forward;
  template <typename F>
  void adjacent(std::uint32_t v, F&& f) const {
    for (std::size_t o = 0; o < 26; ++o) {
      const std::uint32_t u = hash->find(key[v] + adjacent_keys[o]);
      if (u != VoxelHash::kMissing) f(u, adjacent_forward[o]);
    }
  }
  template <typename F>
  void cube(std::uint32_t v, F&& f) const {
    for (std::size_t o = 0; o < cube_size; ++o) {
      const std::uint32_t u = hash->find(key[v] + cube_keys[o]);
      if (u != VoxelHash::kMissing) f(u);
    }
  }
};
}  // namespace

Status Descriptor::validate(const DescriptorConfig& c) {
  if (!(c.voxel_m >= 0.003f && c.voxel_m <= 0.05f)) return Status::kInvalidArgument;
  if (c.radius_voxels < 1 || c.radius_voxels > 3) return Status::kInvalidArgument;
  if (c.min_neighbours < 3) return Status::kInvalidArgument;
  if (!(c.edge_radius_m > 0 && c.plane_radius_m > c.edge_radius_m && c.sphere_ratio > 1))
    return Status::kInvalidArgument;
  return Status::kOk;
}

Descriptor::Descriptor(const DescriptorConfig& config)
    : config_(config),
      config_status_(validate(config)),
      hash_(capacity::kDescriptorHashSlots, VoxelHash::Layout::kScattered),
      key_(capacity::kMaxDescribedVoxels),
      sum_(6 * capacity::kMaxDescribedVoxels),
      members_(capacity::kMaxDescribedVoxels),
      centroid_(3 * capacity::kMaxDescribedVoxels),
      normal_(3 * capacity::kMaxDescribedVoxels),
      curvature_(2 * capacity::kMaxDescribedVoxels),
      neighbours_(26 * capacity::kMaxDescribedVoxels),
      neighbour_count_(capacity::kMaxDescribedVoxels),
      forward_bits_(capacity::kMaxDescribedVoxels),
      type_(capacity::kMaxDescribedVoxels),
      colour_(kColours * capacity::kMaxDescribedVoxels),
      grid_(capacity::kDescriptorGridCells, kNoVoxel),
      cell_(capacity::kMaxDescribedVoxels),
      column_(capacity::kDescriptorGridCells / 16, 0),
      column_of_(capacity::kMaxDescribedVoxels),
      z_of_(capacity::kMaxDescribedVoxels),
      used_(kMaxUsedColours * capacity::kMaxDescribedVoxels),
      used_count_(capacity::kMaxDescribedVoxels) {}

void Descriptor::colour_weights(const float rgb[3], float w[kColours]) {
  for (std::size_t k = 0; k < kColours; ++k) w[k] = 0;
  const float mx = std::max(rgb[0], std::max(rgb[1], rgb[2]));
  const float mn = std::min(rgb[0], std::min(rgb[1], rgb[2]));
  const float s = mx > 0 ? (mx - mn) / mx : 0.0f;
  // Chromatic share: saturation from 0.15 (grey) to 0.25 (a colour); a nearly black voxel has no hue.
  const float chroma = mx < 20.0f ? 0.0f : clamp01((s - 0.15f) / 0.1f);
  const float light = clamp01((mx / 255.0f - 0.25f) / 0.5f);
  w[kLightColour] = (1 - chroma) * light;
  w[kDarkColour] = (1 - chroma) * (1 - light);
  if (chroma <= 0) return;
  float h = 0;  // hue in degrees [0, 360)
  const float d = mx - mn;
  if (mx == rgb[0]) {
    h = 60.0f * std::fmod((rgb[1] - rgb[2]) / d + 6.0f, 6.0f);
  } else if (mx == rgb[1]) {
    h = 60.0f * ((rgb[2] - rgb[0]) / d + 2.0f);
  } else {
    h = 60.0f * ((rgb[0] - rgb[1]) / d + 4.0f);
  }
  // Linear between the two nearest of the 12 hue centres 0, 30, .. 330 degrees.
  const float x = h / 30.0f;
  const float f = std::floor(x);
  const float t = x - f;
  const auto lo = static_cast<std::size_t>(static_cast<int>(f) % 12), hi = (lo + 1) % 12;
  w[lo] += chroma * (1 - t);
  w[hi] += chroma * t;
}

Status Descriptor::compute(const float* xyz, const std::uint8_t* rgb, std::size_t count, float* out) {
  for (std::size_t k = 0; k < kDescriptorLength; ++k) out[k] = 0;
  voxels_ = 0;
  if (config_status_ != Status::kOk) return config_status_;
  hash_.clear();
  // The canonical frame: origin at the points' centroid, axes their principal axes (largest first). The
  // voxel grid is laid in this frame, so that a rotation of the cloud rotates the frame with it and the
  // same grid cuts the object (up to the axes' signs, which the grid's symmetries absorb, and the order
  // of equal axes).
  // The points' moments in one pass, about the first finite point (in double: the sums of squares of
  // offsets of a few decimetres keep their millimetres).
  double s1[3] = {0, 0, 0}, s2[6] = {0, 0, 0, 0, 0, 0}, ref[3] = {0, 0, 0};
  std::size_t finite = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const float* p = xyz + 3 * i;
    if (!(p[0] == p[0] && p[1] == p[1] && p[2] == p[2])) continue;
    if (finite == 0) ref[0] = p[0], ref[1] = p[1], ref[2] = p[2];
    const double x = p[0] - ref[0], y = p[1] - ref[1], z = p[2] - ref[2];
    s1[0] += x, s1[1] += y, s1[2] += z;
    s2[0] += x * x, s2[1] += x * y, s2[2] += x * z, s2[3] += y * y, s2[4] += y * z, s2[5] += z * z;
    ++finite;
  }
  if (finite == 0) return Status::kInvalidArgument;
  const double inv_n = 1.0 / static_cast<double>(finite);
  const Eigen::Vector3d mean_offset(s1[0] * inv_n, s1[1] * inv_n, s1[2] * inv_n);
  const Eigen::Vector3d origin = Eigen::Vector3d(ref[0], ref[1], ref[2]) + mean_offset;
  Eigen::Matrix3d scatter;
  scatter << s2[0], s2[1], s2[2], s2[1], s2[3], s2[4], s2[2], s2[4], s2[5];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> frame;
  frame.computeDirect(scatter * inv_n - mean_offset * mean_offset.transpose());
  Eigen::Matrix3f to_local;  // rows: the principal axes, largest first
  for (int a = 0; a < 3; ++a) to_local.row(a) = frame.eigenvectors().col(2 - a).transpose().cast<float>();
  const Eigen::Vector3f o = origin.cast<float>();
  const float inv = 1.0f / config_.voxel_m;
  // A point's voxel in the canonical frame: floor(local / voxel) per axis; false when out of range.
  const auto cell_of = [&](const float* raw, Vec3& p, std::int32_t f[3]) {
    const Eigen::Vector3f local = to_local * (Eigen::Vector3f(raw[0], raw[1], raw[2]) - o);
    p = {local.x(), local.y(), local.z()};
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      // floor() by truncation, corrected below zero (inlined, unlike the library's floorf without SSE4.1).
      const float c = p[a] * inv;
      if (!(c > -1e6f && c < 1e6f)) inside = false;
      const std::int32_t t = inside ? static_cast<std::int32_t>(c) : 0;
      f[a] = inside && static_cast<float>(t) > c ? t - 1 : t;
    }
    return inside;
  };
  // The voxels' bounds decide the lookup: a dense grid over the bounds plus the neighbourhood's reach on
  // every side when it fits kDescriptorGridCells (an object on the table: one array read per neighbour,
  // most of them empty space), else the hash. Both give every voxel the same index (the order of its first
  // point), so the descriptor is the same either way.
  const int r = config_.radius_voxels;
  std::int32_t lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
  bool any = false;
  // visit(i, p, f) for every finite point i in range: its canonical coordinates p and its voxel f.
  const auto each_point = [&](auto&& visit) {
    for (std::size_t i = 0; i < count; ++i) {
      const float* raw = xyz + 3 * i;
      if (!(raw[0] == raw[0] && raw[1] == raw[1] && raw[2] == raw[2])) continue;
      Vec3 p;
      std::int32_t f[3];
      if (cell_of(raw, p, f)) visit(i, p, f);
    }
  };
  each_point([&](std::size_t, const Vec3&, const std::int32_t* f) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = any ? std::min(lo[a], f[a]) : f[a];
      hi[a] = any ? std::max(hi[a], f[a]) : f[a];
    }
    any = true;
  });
  std::int64_t side[3];
  for (int a = 0; a < 3; ++a) side[a] = static_cast<std::int64_t>(hi[a]) - lo[a] + 1 + 2 * r;
  const bool dense = any && side[0] * side[1] * side[2] <= static_cast<std::int64_t>(capacity::kDescriptorGridCells) &&
                     side[0] * side[1] <= static_cast<std::int64_t>(capacity::kDescriptorGridCells / 16) && side[2] <= 64;
  const std::int64_t sy = side[1], sz = side[2];
  const auto cell_index = [&](const std::int32_t* f) {
    return static_cast<std::uint32_t>(((f[0] - lo[0] + r) * sy + (f[1] - lo[1] + r)) * sz + (f[2] - lo[2] + r));
  };
  // The hash lookup's neighbour offsets as key differences, in the order the passes below visit them:
  // the (2r+1)^3 cube, then the 26 adjacent cells.
  std::size_t cube = 0;
  for (int dx = -r; dx <= r; ++dx)
    for (int dy = -r; dy <= r; ++dy)
      for (int dz = -r; dz <= r; ++dz, ++cube) {
        cube_key_[cube] = offset_key(dx, dy, dz);
      }
  for (std::size_t a = 0, k = 0; a < 27; ++a) {
    const int dx = static_cast<int>(a / 9) - 1, dy = static_cast<int>(a / 3 % 3) - 1, dz = static_cast<int>(a % 3) - 1;
    if (dx == 0 && dy == 0 && dz == 0) continue;
    adjacent_key_[k] = offset_key(dx, dy, dz);
    adjacent_forward_[k] = dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)));
    ++k;
  }
  bool dropped = false;
  std::uint32_t n = 0;
  each_point([&](std::size_t i, const Vec3& p, const std::int32_t* f) {
    std::uint32_t v = VoxelHash::kMissing;
    bool inserted = false;
    if (dense) {
      const std::uint32_t c = cell_index(f);
      v = grid_[c];
      if (v == kNoVoxel) {
        if (n < capacity::kMaxDescribedVoxels) {
          grid_[c] = static_cast<std::uint16_t>(n);
          v = n;
          cell_[n] = c;
          inserted = true;
        } else {
          v = VoxelHash::kMissing;
        }
      }
    } else {
      const std::uint64_t key = voxel_key(static_cast<std::uint32_t>(static_cast<std::int64_t>(f[0]) + kKeyBias),
                                          static_cast<std::uint32_t>(static_cast<std::int64_t>(f[1]) + kKeyBias),
                                          static_cast<std::uint32_t>(static_cast<std::int64_t>(f[2]) + kKeyBias));
      v = n < capacity::kMaxDescribedVoxels ? hash_.find_or_insert(key, n, inserted) : hash_.find(key);
      if (inserted) key_[v] = key;
    }
    if (v == VoxelHash::kMissing) {
      dropped = true;
      return;
    }
    if (inserted) {
      for (int a = 0; a < 6; ++a) sum_[6 * v + static_cast<std::size_t>(a)] = 0;
      members_[v] = 0;
      ++n;
    }
    float* s = &sum_[6 * v];
    s[0] += p[0], s[1] += p[1], s[2] += p[2];
    if (rgb) s[3] += rgb[3 * i], s[4] += rgb[3 * i + 1], s[5] += rgb[3 * i + 2];
    ++members_[v];
  });
  voxels_ = n;
  if (dense)
    for (std::uint32_t v = 0; v < n; ++v) {
      column_of_[v] = static_cast<std::uint32_t>(cell_[v] / static_cast<std::uint64_t>(sz));
      z_of_[v] = static_cast<std::uint8_t>(cell_[v] % static_cast<std::uint64_t>(sz));
      column_[column_of_[v]] |= std::uint64_t{1} << z_of_[v];
    }
  const Status shaped =
      n == 0  ? Status::kInvalidArgument
      : dense ? describe_voxels(DenseLookup{grid_.data(), cell_.data(), column_.data(), column_of_.data(), z_of_.data(), sy, sz, r},
                                rgb != nullptr, out)
              : describe_voxels(HashLookup{&hash_, key_.data(), cube_key_, cube, adjacent_key_, adjacent_forward_},
                                rgb != nullptr, out);
  if (dense)
    for (std::uint32_t v = 0; v < n; ++v) {  // empty again for the next call
      grid_[cell_[v]] = kNoVoxel;
      column_[column_of_[v]] = 0;
    }
  if (shaped != Status::kOk) return shaped;
  return dropped ? Status::kCapacityExceeded : Status::kOk;
}

template <typename Lookup>
Status Descriptor::describe_voxels(const Lookup& find, bool colour, float* out) {
  const std::uint32_t n = static_cast<std::uint32_t>(voxels_);

  // Centroids, colours, and the size cues from the centroids' covariance.
  double mean[3] = {0, 0, 0};
  for (std::uint32_t v = 0; v < n; ++v) {
    const float w = 1.0f / static_cast<float>(members_[v]);
    float col[3];
    for (int a = 0; a < 3; ++a) {
      centroid_[3 * v + static_cast<std::size_t>(a)] = sum_[6 * v + static_cast<std::size_t>(a)] * w;
      col[a] = sum_[6 * v + 3 + static_cast<std::size_t>(a)] * w;
      mean[a] += centroid_[3 * v + static_cast<std::size_t>(a)];
    }
    if (colour) {
      const float* w = &colour_[kColours * v];
      colour_weights(col, &colour_[kColours * v]);
      std::uint8_t used = 0;
      for (std::size_t a = 0; a < kColours; ++a)
        if (w[a] != 0) used_[kMaxUsedColours * v + used++] = static_cast<std::uint8_t>(a);
      used_count_[v] = used;
    }
  }
  for (double& m : mean) m /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t v = 0; v < n; ++v) {
    const Eigen::Vector3d d(centroid_[3 * v] - mean[0], centroid_[3 * v + 1] - mean[1], centroid_[3 * v + 2] - mean[2]);
    cov += d * d.transpose();
  }
  cov /= n;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  // Eigen sorts eigenvalues in increasing order: the largest axis is column 2.
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d axis = eig.eigenvectors().col(2 - a);
    double lo = 1e30, hi = -1e30;
    for (std::uint32_t v = 0; v < n; ++v) {
      const double t = axis.x() * centroid_[3 * v] + axis.y() * centroid_[3 * v + 1] + axis.z() * centroid_[3 * v + 2];
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
    out[kSizeOffset + static_cast<std::size_t>(a)] = static_cast<float>(std::sqrt(std::max(0.0, eig.eigenvalues()(2 - a))));
    out[kSizeOffset + 3 + static_cast<std::size_t>(a)] = static_cast<float>(hi - lo);
  }
  out[kSizeOffset + 6] = std::sqrt(static_cast<float>(n)) * config_.voxel_m;

  // Normals: the smallest principal axis of the centroids of the (2r + 1)^3 cube's occupied cells (the
  // voxel's own included). With r = 1 that cube is the 26-neighbourhood: its occupied cells are listed
  // here, in visiting order (those after the voxel itself are the forward ones), for the two passes below.
  const bool listed = config_.radius_voxels == 1;
  for (std::uint32_t v = 0; v < n; ++v) {
    const float* p = &centroid_[3 * v];
    float m[3] = {0, 0, 0}, c[6] = {0, 0, 0, 0, 0, 0};
    std::uint32_t k = 0;
    std::uint16_t* list = &neighbours_[26 * v];
    std::uint8_t& listed_count = neighbour_count_[v];
    std::uint32_t& forward_bits = forward_bits_[v];
    listed_count = 0, forward_bits = 0;
    bool after = false;
    find.cube(v, [&](std::uint32_t u) {
      if (listed) {
        if (u == v) {
          after = true;
        } else {
          forward_bits |= static_cast<std::uint32_t>(after) << listed_count;
          list[listed_count++] = static_cast<std::uint16_t>(u);
        }
      }
      const float* q = &centroid_[3 * u];
      const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
      m[0] += dx, m[1] += dy, m[2] += dz;
      c[0] += dx * dx, c[1] += dx * dy, c[2] += dx * dz, c[3] += dy * dy, c[4] += dy * dz, c[5] += dz * dz;
      ++k;
    });
    float* nv = &normal_[3 * v];
    if (k < config_.min_neighbours) {
      type_[v] = static_cast<std::uint8_t>(SurfaceType::kNoise);
      nv[0] = nv[1] = nv[2] = 0;
      continue;
    }
    const float w = 1.0f / static_cast<float>(k);
    for (float& x : m) x *= w;
    const float cov[6] = {c[0] * w - m[0] * m[0], c[1] * w - m[0] * m[1], c[2] * w - m[0] * m[2],
                          c[3] * w - m[1] * m[1], c[4] * w - m[1] * m[2], c[5] * w - m[2] * m[2]};
    const Vec3 nrm = smallest_eigenvector(cov);
    nv[0] = nrm.x, nv[1] = nrm.y, nv[2] = nrm.z;
    type_[v] = static_cast<std::uint8_t>(SurfaceType::kPlane);  // refined below
  }

  // Surface types from the principal curvatures of the shape operator fitted to the neighbours' normals
  // (RSD's radii are their inverses): r_min = 1 / k_max, r_max = 1 / k_min.
  const float edge_k = 1.0f / config_.edge_radius_m, plane_k = 1.0f / config_.plane_radius_m;
  for (std::uint32_t v = 0; v < n; ++v) {
    curvature_[2 * v] = curvature_[2 * v + 1] = 0;
    if (type_[v] == static_cast<std::uint8_t>(SurfaceType::kNoise)) continue;
    const Vec3 p = Vec3::from(&centroid_[3 * v]);
    CurvatureFit fit(Vec3::from(&normal_[3 * v]));
    const auto neighbour = [&](std::uint32_t u) {
      // Only neighbours with a normal (noise has none), whatever this pass decides for them; the voxel's
      // own offset is 0 and adds nothing.
      const Vec3 m = Vec3::from(&normal_[3 * u]);
      if (m.x == 0 && m.y == 0 && m.z == 0) return;
      fit.add(Vec3::from(&centroid_[3 * u]) - p, m);
    };
    if (listed) {
      for (std::uint8_t i = 0; i < neighbour_count_[v]; ++i) neighbour(neighbours_[26 * v + i]);
    } else {
      find.cube(v, neighbour);
    }
    float k_max = 0, k_min = 0;
    if (!fit.principal(k_max, k_min)) {
      type_[v] = static_cast<std::uint8_t>(SurfaceType::kNoise);
      continue;
    }
    curvature_[2 * v] = k_max, curvature_[2 * v + 1] = k_min;
    SurfaceType t = SurfaceType::kCylinder;
    if (k_max > edge_k) {
      t = SurfaceType::kEdge;
    } else if (k_max < plane_k) {
      t = SurfaceType::kPlane;
    } else if (k_min * config_.sphere_ratio > k_max) {
      t = SurfaceType::kSphere;
    }
    type_[v] = static_cast<std::uint8_t>(t);
  }

  // Transitions and co-occurrences over the 26-neighbourhood: occupied pairs once each (the 13 forward
  // offsets), an occupied voxel and an empty cell once per empty cell. Both as ordered pairs in square
  // matrices, folded onto the unordered pairs at the end; the colour pairs of a voxel as its weights times
  // the sum of its forward neighbours' weights (the same products, summed first).
  std::uint32_t type_pairs[kSurfaceTypes][kSurfaceTypes] = {};
  float colour_pairs[kColours][kColours] = {};
  std::uint64_t shape_total = 0, pair_total = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::size_t tv = type_[v];
    const float* cv = &colour_[kColours * v];
    float around[kColours] = {};
    std::uint32_t occupied = 0, forward_count = 0;
    const auto adjacent = [&](std::uint32_t u, bool forward) {
      ++occupied;
      if (!forward) return;
      ++type_pairs[tv][type_[u]];
      ++forward_count;
      if (!colour) return;
      // The non-zero weights only (at most four of the 14: two hues, dark and light).
      const float* cu = &colour_[kColours * u];
      for (std::uint8_t j = 0; j < used_count_[u]; ++j) {
        const std::size_t b = used_[kMaxUsedColours * u + j];
        around[b] += cu[b];
      }
    };
    if (listed) {
      for (std::uint8_t i = 0; i < neighbour_count_[v]; ++i) adjacent(neighbours_[26 * v + i], (forward_bits_[v] >> i) & 1u);
    } else {
      find.adjacent(v, adjacent);
    }
    shape_total += forward_count + (26 - occupied);
    pair_total += forward_count;
    // Each empty cell of the 26 once: the pair (empty, this voxel's type).
    type_pairs[0][tv] += 26 - occupied;
    if (!colour) continue;
    for (std::size_t a = 0; a < kColours; ++a) out[kColourOffset + a] += cv[a];
    if (forward_count == 0) continue;
    for (std::uint8_t i = 0; i < used_count_[v]; ++i) {
      const std::size_t a = used_[kMaxUsedColours * v + i];
      for (std::size_t b = 0; b < kColours; ++b) colour_pairs[a][b] += cv[a] * around[b];
    }
  }
  if (shape_total > 0)
    for (std::size_t a = 0; a < kSurfaceTypes; ++a)
      for (std::size_t b = a; b < kSurfaceTypes; ++b) {
        if (a == 0 && b == 0) continue;  // (empty, empty) is never counted
        const std::uint32_t count = type_pairs[a][b] + (a == b ? 0 : type_pairs[b][a]);
        out[kShapeOffset + pair_bin(a, b, kSurfaceTypes) - 1] =
            static_cast<float>(static_cast<double>(count) / static_cast<double>(shape_total));
      }
  for (std::size_t k = 0; k < kColours; ++k) out[kColourOffset + k] /= static_cast<float>(n);
  if (pair_total > 0)
    for (std::size_t a = 0; a < kColours; ++a)
      for (std::size_t b = a; b < kColours; ++b) {
        const float sum = colour_pairs[a][b] + (a == b ? 0.0f : colour_pairs[b][a]);
        out[kColourPairOffset + pair_bin(a, b, kColours)] = static_cast<float>(sum / static_cast<double>(pair_total));
      }
  return Status::kOk;
}

}  // namespace taskrec::objects

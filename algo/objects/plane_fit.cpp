// The table plane: RANSAC over the downsampled cloud with a seeded SplitMix64 generator (the same frame
// gives the same plane on every machine; std::uniform_int_distribution is not specified exactly), each
// hypothesis scored on an even subsample of kRansacScoringPoints, then refined by least squares on all
// inliers (the normal is the eigenvector of the smallest eigenvalue of their covariance).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "algo/objects/segmenter.hpp"

namespace taskrec::objects {

namespace {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
};

}  // namespace

// One least-squares refit on the points within the plane distance of (n, d); `inliers` is their count.
void Segmenter::refine_plane(const float* points, std::uint32_t count, double n[3], double& d,
                             std::uint32_t& inliers) const {
  const double band = config_.plane_distance_m;
  // The sums of the inliers' coordinates and of their products, each in point order (what Eigen's
  // mean += q and second += q q^T would add, without the three products that are repeated).
  double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  double total = 0;
  inliers = 0;
  if (weigh_by_depth_) {
    // Pixels of a camera: each stands for a patch of surface of area proportional to z^2, so weighing
    // each by z^2 fits the plane as a uniform sampling of the surface would (the voxel grid's), not
    // one dominated by the near, densely sampled part.
    for (std::uint32_t i = 0; i < count; ++i) {
      const float* p = &points[3 * i];
      const double x = p[0], y = p[1], z = p[2];
      if (std::abs(n[0] * x + n[1] * y + n[2] * z + d) > band) continue;
      const double w = z * z;
      sx += w * x, sy += w * y, sz += w * z;
      sxx += w * x * x, sxy += w * x * y, sxz += w * x * z, syy += w * y * y, syz += w * y * z, szz += w * z * z;
      total += w;
      ++inliers;
    }
  } else {
    for (std::uint32_t i = 0; i < count; ++i) {
      const float* p = &points[3 * i];
      const double x = p[0], y = p[1], z = p[2];
      if (std::abs(n[0] * x + n[1] * y + n[2] * z + d) > band) continue;
      sx += x, sy += y, sz += z;
      sxx += x * x, sxy += x * y, sxz += x * z, syy += y * y, syz += y * z, szz += z * z;
      ++inliers;
    }
    total = inliers;
  }
  if (inliers < 3 || !(total > 0)) return;
  Eigen::Vector3d mean(sx, sy, sz);
  Eigen::Matrix3d second;
  second << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  mean /= total;
  const Eigen::Matrix3d cov = second / total - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();  // eigenvalues ascending
  if (!normal.allFinite()) return;
  const double sign = normal.dot(Eigen::Vector3d(n[0], n[1], n[2])) < 0 ? -1.0 : 1.0;
  for (int a = 0; a < 3; ++a) n[a] = sign * normal[a];
  d = -(n[0] * mean[0] + n[1] * mean[1] + n[2] * mean[2]);
}

Status Segmenter::track_plane() {
  if (config_status_ != Status::kOk) return config_status_;
  return track_plane_to(centroid_.data(), counts_.downsampled_points);
}

Status Segmenter::track_plane_to(const float* points, std::uint32_t count) {
  counts_.plane_kept = false;
  if (previous_plane_.found) {
    const float band = config_.plane_distance_m;
    std::uint32_t inliers = 0;
    for (std::uint32_t i = 0; i < count; ++i) inliers += std::abs(previous_plane_.distance(&points[3 * i])) <= band;
    if (inliers >= config_.min_plane_points &&
        static_cast<float>(inliers) >= config_.keep_fraction * static_cast<float>(previous_plane_.inliers)) {
      plane_ = previous_plane_;
      plane_.inliers = inliers;
      counts_.plane_kept = true;
      return Status::kOk;
    }
  }
  return fit_plane_to(points, count);
}

Status Segmenter::organized_plane(const float* xyz, std::size_t width, std::size_t height, bool track) {
  begin_frame();
  if (config_status_ != Status::kOk) return config_status_;
  if (xyz == nullptr && width * height > 0) return Status::kInvalidArgument;
  // The sample: every s-th pixel of every s-th row, s the smallest step that keeps it within
  // kMaxPlaneSamples, starting half a step in (the grid's cells are sampled at their centres).
  std::size_t s = 1;
  while (((width + s - 1) / s) * ((height + s - 1) / s) > capacity::kMaxPlaneSamples) ++s;
  const Vec3 lo = config_.crop_min;
  const Vec3 hi = config_.crop_max;
  float* out = sample_.data();
  std::uint32_t n = 0;
  for (std::size_t v = s / 2; v < height; v += s)
    for (std::size_t u = s / 2; u < width; u += s) {
      const float* q = xyz + 3 * (v * width + u);
      if (!(q[0] >= lo[0] && q[0] <= hi[0] && q[1] >= lo[1] && q[1] <= hi[1] && q[2] >= lo[2] && q[2] <= hi[2]))
        continue;  // NaN (a hole) or outside the crop
      out[3 * n] = q[0], out[3 * n + 1] = q[1], out[3 * n + 2] = q[2];
      ++n;
    }
  counts_.plane_samples = n;
  weigh_by_depth_ = true;
  const Status st = track ? track_plane_to(out, n) : fit_plane_to(out, n);
  weigh_by_depth_ = false;
  return st;
}

Status Segmenter::fit_plane() {
  if (config_status_ != Status::kOk) {
    plane_ = Plane{};
    return config_status_;
  }
  return fit_plane_to(centroid_.data(), counts_.downsampled_points);
}

Status Segmenter::fit_plane_to(const float* points, std::uint32_t n) {
  plane_ = Plane{};
  if (n < 3 || n < config_.min_plane_points) return Status::kOk;  // too few points for a table

  const std::uint32_t stride =
      n > capacity::kRansacScoringPoints ? static_cast<std::uint32_t>(n / capacity::kRansacScoringPoints) : 1;
  const float band = config_.plane_distance_m;
  // The scoring subsample as three arrays of coordinates, so that scoring a hypothesis is one vectorised
  // pass (four points per instruction) instead of a strided walk through the cloud; the same float
  // operations per point, so the same scores.
  const std::uint32_t scored = std::min<std::uint32_t>((n + stride - 1) / stride, capacity::kRansacScoringPoints);
  float* sx = score_xyz_.data();
  float* sy = sx + capacity::kRansacScoringPoints;
  float* sz = sy + capacity::kRansacScoringPoints;
  for (std::uint32_t k = 0; k < scored; ++k) {
    const float* p = &points[3 * static_cast<std::size_t>(k) * stride];
    sx[k] = p[0], sy[k] = p[1], sz[k] = p[2];
  }
  SplitMix64 rng{config_.seed};
  float best[4] = {0, 0, 0, 0};
  std::uint32_t best_score = 0;
  // Adaptive stop, as PCL's RANSAC: once the best inlier fraction w makes it 99 % likely that some
  // sample so far was all inliers (k >= log(0.01) / log(1 - w^3)), further samples are not drawn; at
  // least kMinRansacIterations are, so that one lucky early sample does not decide alone.
  constexpr std::uint32_t kMinRansacIterations = 32;
  double needed = static_cast<double>(config_.ransac_iterations);
  for (std::uint32_t it = 0; it < config_.ransac_iterations; ++it) {
    if (it >= kMinRansacIterations && static_cast<double>(it) >= needed) break;
    const std::uint32_t i0 = rng.below(n), i1 = rng.below(n), i2 = rng.below(n);
    if (i0 == i1 || i1 == i2 || i0 == i2) continue;
    const Vec3 p0 = Vec3::from(&points[3 * i0]);
    const Vec3 p1 = Vec3::from(&points[3 * i1]);
    const Vec3 p2 = Vec3::from(&points[3 * i2]);
    Vec3 h = cross(p1 - p0, p2 - p0);
    const float len = norm(h);
    if (!(len > 1e-9f)) continue;  // collinear sample
    for (int a = 0; a < 3; ++a) h[a] /= len;
    const float d = -dot(h, p0);
    const float h0 = h.x, h1 = h.y, h2 = h.z;
    std::uint32_t score = 0;
    for (std::uint32_t k = 0; k < scored; ++k) score += std::abs(h0 * sx[k] + h1 * sy[k] + h2 * sz[k] + d) <= band;
    if (score > best_score) {
      best_score = score;
      best[0] = h.x, best[1] = h.y, best[2] = h.z, best[3] = d;
      const double w = static_cast<double>(score) / scored;
      const double miss = 1.0 - w * w * w;
      needed = miss <= 0.0 ? 0.0 : miss >= 1.0 ? needed : std::log(0.01) / std::log(miss);
    }
  }
  if (best_score < 3) return Status::kOk;

  double normal[3] = {best[0], best[1], best[2]};
  double d = best[3];
  std::uint32_t inliers = 0;
  for (std::uint32_t r = 0; r < config_.refine_iterations; ++r) refine_plane(points, n, normal, d, inliers);
  // The inliers of the final plane.
  inliers = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const float* p = &points[3 * i];
    inliers += std::abs(normal[0] * p[0] + normal[1] * p[1] + normal[2] * p[2] + d) <= band;
  }
  if (inliers < config_.min_plane_points) return Status::kOk;
  const double sign = d < 0 ? -1.0 : 1.0;  // the camera on the positive side
  plane_.a = static_cast<float>(sign * normal[0]);
  plane_.b = static_cast<float>(sign * normal[1]);
  plane_.c = static_cast<float>(sign * normal[2]);
  plane_.d = static_cast<float>(sign * d);
  plane_.found = true;
  plane_.inliers = inliers;
  return Status::kOk;
}

}  // namespace taskrec::objects

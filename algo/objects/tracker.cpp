#include "algo/objects/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace taskrec::objects {

namespace {
constexpr int kSide = static_cast<int>(capacity::kTrackerGridSide);

// The rotation (row-major 3x3) taking unit vector a to unit vector b: I + [v]x + [v]x^2 / (1 + c), v = a x b,
// c = a . b; the identity when they (nearly) oppose, which a grip never swings to.
void rotation_between(Vec3 a, Vec3 b, float* r) {
  const Vec3 v = cross(a, b);
  const float c = dot(a, b);
  for (int i = 0; i < 9; ++i) r[i] = (i % 4 == 0) ? 1.0f : 0.0f;
  if (c < -0.99f) return;
  const float k = 1.0f / (1.0f + c);
  const float vx[9] = {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      float sq = 0;
      for (int m = 0; m < 3; ++m) sq += vx[3 * i + m] * vx[3 * m + j];
      r[3 * i + j] += vx[3 * i + j] + k * sq;
    }
}
}  // namespace

Status Tracker::validate(const TrackerConfig& c) {
  if (c.particles < 1 || c.particles > capacity::kMaxParticles) return Status::kInvalidArgument;
  if (!(c.voxel_m >= 0.005f && c.voxel_m <= 0.02f)) return Status::kInvalidArgument;
  if (!(c.position_noise_m > 0) || !(c.velocity_noise_m >= 0) || !(c.init_spread_m >= 0)) return Status::kInvalidArgument;
  if (!(c.sharpness > 0) || !(c.lost_score >= 0 && c.lost_score < 1)) return Status::kInvalidArgument;
  if (!(c.grip_sigma_m >= 0)) return Status::kInvalidArgument;
  return Status::kOk;
}

Tracker::Tracker(const TrackerConfig& config) : config_(config), config_status_(validate(config)) {}

std::uint64_t Tracker::next() {  // SplitMix64
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Tracker::normal() {  // Box-Muller, both values used
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(next() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2 * 3.141592653589793 * u2);
  has_spare_ = true;
  return r * std::cos(2 * 3.141592653589793 * u2);
}

Status Tracker::init(Vec3 centre, const float* points, std::size_t count, const Vec3* hand) {
  initialised_ = false;
  if (config_status_ != Status::kOk || count == 0) return Status::kInvalidArgument;
  state_ = config_.seed;
  has_spare_ = false;
  // The template: every points/kMaxTemplatePoints-th point, relative to the centre.
  const std::size_t stride = (count + capacity::kMaxTemplatePoints - 1) / capacity::kMaxTemplatePoints;
  template_count_ = 0;
  for (std::size_t i = 0; i < count && template_count_ < capacity::kMaxTemplatePoints; i += stride) {
    const float* p = points + 3 * i;
    if (!(p[0] == p[0] && p[1] == p[1] && p[2] == p[2])) continue;
    for (int a = 0; a < 3; ++a) template_[template_count_][a] = p[a] - centre[a];
    ++template_count_;
  }
  if (template_count_ == 0) return Status::kInvalidArgument;
  for (std::size_t k = 0; k < config_.particles; ++k) {
    for (int a = 0; a < 3; ++a) {
      pos_[k][a] = centre[a] + static_cast<float>(config_.init_spread_m * normal());
      vel_[k][a] = 0;
    }
    weight_[k] = 1.0f / static_cast<float>(config_.particles);
  }
  has_hand_ = hand != nullptr;
  if (hand) hand_ = *hand;
  grip_ = -1;
  if (hand && config_.grip_sigma_m > 0) {
    grip_ = distance(centre, *hand);
    if (grip_ < 1e-3f) grip_ = -1;  // the hand at the centre: no direction to swing
    for (int a = 0; a < 3; ++a) grip_dir_[a] = grip_ > 0 ? (centre[a] - (*hand)[a]) / grip_ : 0.0f;
  }
  estimate_ = centre;
  initialised_ = true;
  return Status::kOk;
}

float Tracker::score(const float* x, const float* r) const {
  const float inv = 1.0f / config_.voxel_m;
  int hits = 0;
  for (std::size_t t = 0; t < template_count_; ++t) {
    const float* q = template_[t];
    const float p0 = r ? r[0] * q[0] + r[1] * q[1] + r[2] * q[2] : q[0];
    const float p1 = r ? r[3] * q[0] + r[4] * q[1] + r[5] * q[2] : q[1];
    const float p2 = r ? r[6] * q[0] + r[7] * q[1] + r[8] * q[2] : q[2];
    const float ti = (x[0] + p0 - origin_[0]) * inv;
    const float tj = (x[1] + p1 - origin_[1]) * inv;
    const float tk = (x[2] + p2 - origin_[2]) * inv;
    // floor(t) is a cell of the grid only for 0 <= t < kSide (false for NaN too), and there floor is the
    // truncation: no call to floor per coordinate.
    constexpr float side = static_cast<float>(kSide);
    if (!(ti >= 0 && tj >= 0 && tk >= 0 && ti < side && tj < side && tk < side)) continue;
    const int i = static_cast<int>(ti), j = static_cast<int>(tj), k = static_cast<int>(tk);
    hits += grid_[(static_cast<std::size_t>(i) * kSide + static_cast<std::size_t>(j)) * kSide + static_cast<std::size_t>(k)];
  }
  return static_cast<float>(hits) / static_cast<float>(2 * template_count_);
}

Status Tracker::step(const float* points, std::size_t count, const Vec3* hand, TrackEstimate& out) {
  if (!initialised_) return Status::kInvalidArgument;
  const std::size_t n = config_.particles;
  // Predict.
  Vec3 d;
  const bool use_hand = hand != nullptr && has_hand_;
  if (use_hand)
    for (int a = 0; a < 3; ++a) d[a] = (*hand)[a] - hand_[a];
  has_hand_ = hand != nullptr;
  if (hand) hand_ = *hand;
  double mean[3] = {0, 0, 0};
  for (std::size_t k = 0; k < n; ++k) {
    for (int a = 0; a < 3; ++a) {
      // With the hand, the velocity is the object's relative to the hand (a tilt about the grip).
      vel_[k][a] += static_cast<float>(config_.velocity_noise_m * normal());
      pos_[k][a] += (use_hand ? d[a] : 0.0f) + vel_[k][a] + static_cast<float>(config_.position_noise_m * normal());
      mean[a] += pos_[k][a];
    }
  }
  // The occupancy grid around the prediction.
  const float v = config_.voxel_m, inv = 1.0f / v;
  for (int a = 0; a < 3; ++a)
    origin_[a] = (std::floor(static_cast<float>(mean[a] / static_cast<double>(n)) * inv) - kSide / 2) * v;
  std::memset(grid_, 0, sizeof grid_);
  for (std::size_t p = 0; p < count; ++p) {
    const float* q = points + 3 * p;
    const float fi = (q[0] - origin_[0]) * inv, fj = (q[1] - origin_[1]) * inv, fk = (q[2] - origin_[2]) * inv;
    if (!(fi >= 1 && fj >= 1 && fk >= 1 && fi < kSide - 1 && fj < kSide - 1 && fk < kSide - 1)) continue;  // NaN too
    const auto i = static_cast<std::size_t>(fi), j = static_cast<std::size_t>(fj), k = static_cast<std::size_t>(fk);
    const std::size_t c = (i * kSide + j) * kSide + k;
    if (grid_[c] == 2) continue;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          std::uint8_t& g = grid_[static_cast<std::size_t>(static_cast<long>(c) + (di * kSide + dj) * kSide + dk)];
          if (g == 0) g = 1;
        }
    grid_[c] = 2;
  }
  // Weigh.
  // Log-weights: sharpness x template score, minus the grip term; normalised by the largest.
  float best = 0, top = -1e30f;
  const bool grip = hand != nullptr && grip_ >= 0;
  const float inv_two_sigma2 = grip ? 0.5f / (config_.grip_sigma_m * config_.grip_sigma_m) : 0.0f;
  for (std::size_t k = 0; k < n; ++k) {
    float lw = 0;
    float s = 0;
    if (grip) {
      const float dx = pos_[k][0] - hand->x, dy = pos_[k][1] - hand->y, dz = pos_[k][2] - hand->z;
      const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
      const float e = len - grip_;
      lw -= e * e * inv_two_sigma2;
      float r[9];
      const Vec3 dir{dx / len, dy / len, dz / len};
      rotation_between(grip_dir_, dir, r);
      s = score(pos_[k], r);
    } else {
      s = score(pos_[k], nullptr);
    }
    best = std::max(best, s);
    lw += config_.sharpness * s;
    weight_[k] = lw;
    top = std::max(top, lw);
  }
  double total = 0;
  for (std::size_t k = 0; k < n; ++k) {
    weight_[k] = std::exp(weight_[k] - top);
    total += weight_[k];
  }
  double est[3] = {0, 0, 0}, vest[3] = {0, 0, 0}, sq = 0;
  for (std::size_t k = 0; k < n; ++k) {
    weight_[k] = static_cast<float>(weight_[k] / total);
    sq += static_cast<double>(weight_[k]) * weight_[k];
    for (int a = 0; a < 3; ++a) {
      est[a] += static_cast<double>(weight_[k]) * pos_[k][a];
      vest[a] += static_cast<double>(weight_[k]) * vel_[k][a];
    }
  }
  out.score = best;
  out.lost = best < config_.lost_score;
  for (int a = 0; a < 3; ++a) {
    out.position[a] = static_cast<float>(est[a]);
    out.velocity[a] = static_cast<float>(vest[a]);
    estimate_[a] = out.position[a];
  }
  // Systematic resampling, every frame (sampling importance resampling: the weights start equal).
  (void)sq;
  {
    const double step = 1.0 / static_cast<double>(n);
    double u = static_cast<double>(next() >> 11) * 0x1.0p-53 * step;
    double c = weight_[0];
    std::size_t i = 0;
    for (std::size_t k = 0; k < n; ++k) {
      while (u > c && i + 1 < n) c += weight_[++i];
      std::memcpy(new_pos_[k], pos_[i], sizeof pos_[i]);
      std::memcpy(new_vel_[k], vel_[i], sizeof vel_[i]);
      u += step;
    }
    std::memcpy(pos_, new_pos_, n * sizeof pos_[0]);
    std::memcpy(vel_, new_vel_, n * sizeof vel_[0]);
    for (std::size_t k = 0; k < n; ++k) weight_[k] = static_cast<float>(step);
  }
  return Status::kOk;
}

}  // namespace taskrec::objects

#pragma once
// Tracking the manipulated object (Algorithm 1: the object closest to the user's hand, every frame) with a
// particle filter of a fixed number of particles.
//   state       the object's centre and velocity (m, m per frame), in the camera frame;
//   motion      v' = v + N(0, velocity_noise), x' = x + d + v' + N(0, position_noise), where d is the hand's
//               displacement since the last frame when the hand is given (the object moves with the hand
//               that holds it; v is then the motion relative to the hand, a tilt), else 0;
//   likelihood  the object's template (its downsampled points at init, relative to its centre, thinned to
//               kMaxTemplatePoints) placed at the particle: the share of template points that fall on an
//               occupied voxel of this frame (1) or next to one (1/2), over a 1 cm occupancy grid built
//               around the prediction; weight exp(sharpness (score - best score)), times the rigid grip
//               exp(-(|x - hand| - g)^2 / (2 grip_sigma^2)) when the hand is given, g its distance at init
//               and with the grip the template swings with the object: it is turned by the rotation that
//               takes the hand-to-centre direction at init to the particle's (a rigidly held object tilted
//               about the hand, as in a pour);
//   estimate    the weighted mean; then systematic resampling, every frame.
// Every buffer is a member array; init() and step() allocate nothing.
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "algo/geometry/vec3.hpp"
#include "algo/status.hpp"

namespace taskrec::objects {

struct TrackerConfig {
  std::size_t particles = 256;         // [1, kMaxParticles]; the issue asks for at least 200
  float voxel_m = 0.01f;               // occupancy grid voxel, m; [0.005, 0.02]
  float position_noise_m = 0.008f;     // random walk of the centre per frame, m; > 0
  float velocity_noise_m = 0.003f;     // random walk of the velocity per frame, m; >= 0
  float init_spread_m = 0.01f;         // particles' spread around the initial centre, m; >= 0
  float sharpness = 30.0f;             // likelihood exponent per unit of template score; > 0
  float lost_score = 0.15f;            // best score below this: the object is reported lost; [0, 1)
  float grip_sigma_m = 0.01f;          // spread of the centre's distance to the hand, m; 0: no grip term
  std::uint64_t seed = 0x747261636b657221ull;
};

struct TrackEstimate {
  Vec3 position;                  // the object's centre, m
  Vec3 velocity;                  // m per frame
  float score = 0;                // the best particle's template score, [0, 1]
  bool lost = false;              // score below lost_score: the position is only the prediction
};

class Tracker {
 public:
  static Status validate(const TrackerConfig& config);
  explicit Tracker(const TrackerConfig& config = TrackerConfig{});

  // Starts on an object: its centre and its points (3 floats each, e.g. ObjectRecognizer::cluster_points),
  // and the hand's position (nullptr: not known). Call it when the hand grasps the object: the distance
  // between hand and centre then is the grip's. kInvalidArgument: bad configuration or no point.
  Status init(Vec3 centre, const float* points, std::size_t count, const Vec3* hand);
  // One frame: `points` are this frame's points (any cloud: the segmenter's downsampled points; those
  // outside the grid around the prediction are skipped), `hand` the hand's position or nullptr.
  Status step(const float* points, std::size_t count, const Vec3* hand, TrackEstimate& out);

  bool initialised() const { return initialised_; }
  std::size_t template_size() const { return template_count_; }
  const TrackerConfig& config() const { return config_; }

 private:
  double normal();
  std::uint64_t next();
  float score(const float* x, const float* rotation) const;

  TrackerConfig config_;
  Status config_status_;
  bool initialised_ = false;
  std::uint64_t state_ = 0;
  bool has_spare_ = false;
  double spare_ = 0;
  float pos_[capacity::kMaxParticles][3] = {};
  float vel_[capacity::kMaxParticles][3] = {};
  float new_pos_[capacity::kMaxParticles][3] = {};
  float new_vel_[capacity::kMaxParticles][3] = {};
  float weight_[capacity::kMaxParticles] = {};
  float template_[capacity::kMaxTemplatePoints][3] = {};
  std::size_t template_count_ = 0;
  Vec3 hand_;
  bool has_hand_ = false;
  float grip_ = -1;  // centre-to-hand distance at init, m; < 0: none
  Vec3 grip_dir_;  // hand-to-centre direction at init
  Vec3 estimate_;
  // Occupancy: 2 on a voxel holding a point, 1 next to one, 0 elsewhere; origin_ is its corner, m.
  std::uint8_t grid_[capacity::kTrackerGridSide * capacity::kTrackerGridSide * capacity::kTrackerGridSide] = {};
  Vec3 origin_;
};

}  // namespace taskrec::objects

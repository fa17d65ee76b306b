#include "firmware_like/stages/track_stage.hpp"

#include <algorithm>

#include "algo/dbn/task_model.hpp"

namespace taskrec::loop {

namespace {
// Half a second without the object: it is not in the hand.
constexpr std::uint32_t kMaxLostFrames = 15;
}  // namespace

bool TrackStage::init(const StageContext& ctx, std::string& error) {
  ctx_ = ctx;
  const io::PerceptionSettings& ps = ctx.config->perception;
  objects::TrackerConfig tc;
  tc.particles = ps.particles;
  tc.voxel_m = std::clamp(ps.voxel_m, 0.005f, 0.02f);
  if (objects::Tracker::validate(tc) != Status::kOk) {
    error = ctx.config->path + ": perception: `particles` must be at most " + std::to_string(capacity::kMaxParticles);
    return false;
  }
  tracker_ = std::make_unique<objects::Tracker>(tc);
  points_.assign(3 * hal::kPixels, 0.0f);
  return true;
}

void TrackStage::start(CycleData& c, std::size_t n, Vec3 shift) {
  const scene::TableObject& t = c.scene[n];
  const Vec3 centre = t.object.centroid + shift;
  float* abs = points_.data();
  for (std::size_t i = 0; i < t.shape.size(); ++i) {
    const Vec3 p = t.shape[i] + centre;
    abs[3 * i] = p.x;
    abs[3 * i + 1] = p.y;
    abs[3 * i + 2] = p.z;
  }
  if (tracker_->init(centre, abs, t.shape.size(), c.hand.ok ? &c.hand.p : nullptr) != Status::kOk) return;
  TrackedObject& o = c.tracked;
  o.active = true;
  o.position = centre;
  o.label = t.object.label;
  o.p = t.object.p;
  o.row = t.p;
  o.scene_index = static_cast<long>(n);
  lost_frames_ = 0;
}

void TrackStage::stop(CycleData& c) {
  TrackedObject& t = c.tracked;
  if (!t.active) return;
  t.active = false;
  if (t.scene_index >= 0) {
    scene::TableObject& s = c.scene[static_cast<std::size_t>(t.scene_index)];
    scene::SceneObject& o = s.object;
    for (int a = 0; a < 3; ++a) o.top[a] += t.position[a] - o.centroid[a];
    o.centroid = t.position;
    o.label = t.label;
    o.p = t.p;
    s.p = t.row;
  }
  t.scene_index = -1;
}

std::size_t TrackStage::gather(const CycleData& c) {
  // The pixels of the cube of half size w around the object's last position, back-projected.
  const hal::Intrinsics& k = ctx_.config->kinect.rgb;
  const io::PerceptionSettings& ps = ctx_.config->perception;
  const float w = ps.track_window_m;
  const Vec3 p = c.tracked.position;
  const float z0 = std::max(p.z - w, 0.3f), z1 = p.z + w;
  const auto u_of = [&](float x, float z) { return static_cast<long>(k.fx * x / z + k.cx); };
  const auto v_of = [&](float y, float z) { return static_cast<long>(k.fy * y / z + k.cy); };
  const long last_u = static_cast<long>(hal::kWidth) - 1, last_v = static_cast<long>(hal::kHeight) - 1;
  const long u0 = std::clamp(std::min(u_of(p.x - w, z0), u_of(p.x - w, z1)), 0L, last_u);
  const long u1 = std::clamp(std::max(u_of(p.x + w, z0), u_of(p.x + w, z1)), 0L, last_u);
  const long v0 = std::clamp(std::min(v_of(p.y - w, z0), v_of(p.y - w, z1)), 0L, last_v);
  const long v1 = std::clamp(std::max(v_of(p.y + w, z0), v_of(p.y + w, z1)), 0L, last_v);
  const long stride = static_cast<long>(ps.track_stride);
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  std::size_t n = 0;
  float* out = points_.data();
  for (long v = v0; v <= v1; v += stride) {
    const std::uint16_t* row = c.frame.depth_mm + static_cast<std::size_t>(v) * hal::kWidth;
    for (long u = u0; u <= u1; u += stride) {
      const float z = static_cast<float>(row[u]) * 0.001f;
      if (!(z >= z0 && z <= z1)) continue;
      out[3 * n] = (static_cast<float>(u) - static_cast<float>(k.cx)) * z * ifx;
      out[3 * n + 1] = (static_cast<float>(v) - static_cast<float>(k.cy)) * z * ify;
      out[3 * n + 2] = z;
      ++n;
    }
  }
  return n;
}

void TrackStage::run(CycleData& c) {
  if (!c.frame_ok || !c.tracked.active) return;
  const std::size_t n = gather(c);
  objects::TrackEstimate e;
  if (tracker_->step(points_.data(), n, c.hand.ok ? &c.hand.p : nullptr, e) != Status::kOk) {
    stop(c);
    return;
  }
  c.tracked.position = e.position;
  if (hand::HandSample* row = c.hand_history.at(c.frame.number)) {
    row->object_ok = !e.lost;
    row->object = e.position;
  }
  lost_frames_ = e.lost ? lost_frames_ + 1 : 0;
  events::TrackedEvent t;
  t.cycle = c.cycle;
  t.frame = c.frame.number;
  t.label = c.tracked.label >= 0 && ctx_.model ? ctx_.model->object_names[static_cast<std::size_t>(c.tracked.label)].c_str()
                                               : nullptr;
  t.p = c.tracked.p;
  t.position = e.position;
  t.score = e.score;
  t.lost = e.lost;
  if (c.truth_ok && c.truth.in_hand >= 0) t.truth = ctx_.hal->truth->object_name(static_cast<std::size_t>(c.truth.in_hand));
  ctx_.log->emit(t);
  if (lost_frames_ > kMaxLostFrames) stop(c);
}

}  // namespace taskrec::loop

#include "hal/fake/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace taskrec::hal::sim {

namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct XorShift {
  std::uint64_t s;
  std::uint64_t next() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
};

}  // namespace

Vec3 Renderer::to_camera(Vec3 w) const {
  const Vec3 d = w - layout_.camera;
  return {dot(d, cx_), dot(d, cy_), dot(d, cz_)};
}

void Renderer::init(const KinectModel& model, const KitchenLayout& layout, const BodySpec& body,
                    const Scenario& scenario) {
  model_ = model;
  table_.build(model);
  layout_ = layout;
  body_ = body;
  scenario_ = &scenario;
  camera_axes(layout.camera_yaw_rad, layout.camera_pitch_rad, cx_, cy_, cz_);
  light_ = normalized(Vec3{0.3f, -1.0f, 1.4f});
  ray_.resize(kPixels);
  inv_ray_length_.resize(kPixels);
  const auto& in = model.rgb;
  for (std::size_t v = 0; v < kHeight; ++v) {
    for (std::size_t u = 0; u < kWidth; ++u) {
      const float dx = static_cast<float>((static_cast<double>(u) - in.cx) / in.fx);
      const float dy = static_cast<float>((static_cast<double>(v) - in.cy) / in.fy);
      ray_[v * kWidth + u] = cx_ * dx + cy_ * dy + cz_;
      inv_ray_length_[v * kWidth + u] = 1.0f / norm(ray_[v * kWidth + u]);
    }
  }
  // A seeded table of standard normals (Box-Muller), shared by every frame.
  std::uint64_t st = scenario.seed * 0x2545F4914F6CDD1Dull + 7;
  for (std::size_t k = 0; k < gauss_.size(); k += 2) {
    const double u1 = (static_cast<double>(splitmix(st) >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(splitmix(st) >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    gauss_[k] = static_cast<float>(r * std::cos(2 * 3.141592653589793 * u2));
    gauss_[k + 1] = static_cast<float>(r * std::sin(2 * 3.141592653589793 * u2));
  }
  // The static room: floor, back wall, the table top as a slab.
  bg_z_.assign(kPixels, kFar);
  bg_rgb_.assign(kPixels * 3, 0);
  z_.assign(kPixels, kFar);
  Shape top;
  top.kind = ShapeKind::kBox;
  top.centre = {0.5f * (layout.table_x0 + layout.table_x1), 0.5f * (layout.table_y0 + layout.table_y1),
                layout.table_top_z - 0.5f * layout.table_thickness};
  top.half = {0.5f * (layout.table_x1 - layout.table_x0), 0.5f * (layout.table_y1 - layout.table_y0),
              0.5f * layout.table_thickness};
  top.rgb[0] = 222, top.rgb[1] = 214, top.rgb[2] = 200;
  const Vec3 o = layout.camera;
  for (std::size_t k = 0; k < kPixels; ++k) {
    const Vec3 d = ray_[k];
    float best = kFar;
    std::uint8_t col[3] = {0, 0, 0};
    float lambert = 1.0f;
    if (d.z < 0) {  // the floor, z = 0: tiles of grey
      const float t = -o.z / d.z;
      const Vec3 p = o + d * t;
      best = t;
      const bool tile = (static_cast<int>(std::floor(p.x / 0.3f)) + static_cast<int>(std::floor(p.y / 0.3f))) & 1;
      col[0] = col[1] = col[2] = tile ? 120 : 150;
      lambert = dot(Vec3{0, 0, 1}, light_);
    }
    if (d.y > 0) {  // the back wall
      const float t = (layout.wall_y - o.y) / d.y;
      if (t < best) {
        best = t;
        col[0] = 205, col[1] = 200, col[2] = 180;
        lambert = 0.7f;
      }
    }
    float t = 0;
    Vec3 n;
    if (intersect(top, o, d, best, t, n)) {
      best = t;
      col[0] = top.rgb[0], col[1] = top.rgb[1], col[2] = top.rgb[2];
      lambert = std::max(0.0f, -dot(n, normalized(d))) * 0.5f + 0.5f * std::max(0.0f, dot(n, light_));
    }
    bg_z_[k] = best;
    const float f = 0.35f + 0.65f * std::clamp(lambert, 0.0f, 1.0f);
    for (int c3 = 0; c3 < 3; ++c3) bg_rgb_[3 * k + static_cast<std::size_t>(c3)] = static_cast<std::uint8_t>(col[c3] * f);
  }
  // The objects at home, baked into one background per object that may be in the hand.
  const std::vector<float> room_z = bg_z_;
  const std::vector<std::uint8_t> room_rgb = bg_rgb_;
  bg_z_.assign(kPixels * (kKitchenObjects + 1), kFar);
  bg_rgb_.assign(kPixels * 3 * (kKitchenObjects + 1), 0);
  bg_id_.assign(kPixels * (kKitchenObjects + 1), kNoObject);
  any_hard_to_see_ = false;
  for (bool h : scenario.hard_to_see) any_hard_to_see_ = any_hard_to_see_ || h;
  Pose home;
  for (std::size_t o = 0; o < kKitchenObjects; ++o) home.object_centre[o] = object_home(o, layout);
  for (std::size_t version = 0; version <= kKitchenObjects; ++version) {
    z_ = room_z;
    id_.assign(kPixels, kNoObject);
    std::uint8_t* rgb = bg_rgb_.data() + version * kPixels * 3;
    std::memcpy(rgb, room_rgb.data(), kPixels * 3);
    for (std::size_t o = 0; o < kKitchenObjects; ++o) {
      if (version != o + 1) draw_object(home, o, rgb);
    }
    std::memcpy(bg_z_.data() + version * kPixels, z_.data(), kPixels * sizeof(float));
    std::memcpy(bg_id_.data() + version * kPixels, id_.data(), kPixels);
  }
  drawing_ = kNoObject;
  for (std::size_t o = 0; o < kKitchenObjects; ++o) home_box_[o] = Box{kWidth, kHeight, 0, 0};
  for (std::size_t k = 0; k < kPixels; ++k) {
    const std::uint8_t o = bg_id_[k];
    if (o == kNoObject) continue;
    Box& b = home_box_[o];
    const std::size_t u = k % kWidth, v = k / kWidth;
    b.u0 = std::min(b.u0, u), b.v0 = std::min(b.v0, v), b.u1 = std::max(b.u1, u), b.v1 = std::max(b.v1, v);
  }
}

void Renderer::object_views(int held, GroundTruth& truth) const {
  truth.view_u.fill(-1);
  truth.view_v.fill(-1);
  truth.view_pixels.fill(0);
  for (std::size_t o = 0; o < kKitchenObjects; ++o) {
    const Box& b = home_box_[o];
    if (static_cast<int>(o) == held || scenario_->hard_to_see[o] || b.u1 < b.u0) continue;
    // The mean of the visible pixels, then the visible pixel nearest it (the mean of a partly hidden or
    // concave view may fall off the object).
    std::uint64_t n = 0, su = 0, sv = 0;
    for (std::size_t v = b.v0; v <= b.v1; ++v) {
      for (std::size_t u = b.u0; u <= b.u1; ++u) {
        if (id_[v * kWidth + u] != o) continue;
        ++n, su += u, sv += v;
      }
    }
    if (n == 0) continue;
    const double mu = static_cast<double>(su) / static_cast<double>(n), mv = static_cast<double>(sv) / static_cast<double>(n);
    double best = 1e30;
    for (std::size_t v = b.v0; v <= b.v1; ++v) {
      for (std::size_t u = b.u0; u <= b.u1; ++u) {
        if (id_[v * kWidth + u] != o) continue;
        const double du = static_cast<double>(u) - mu, dv = static_cast<double>(v) - mv;
        if (du * du + dv * dv < best) {
          best = du * du + dv * dv;
          truth.view_u[o] = static_cast<std::int16_t>(u);
          truth.view_v[o] = static_cast<std::int16_t>(v);
        }
      }
    }
    truth.view_pixels[o] = static_cast<std::uint32_t>(n);
  }
}

void Renderer::draw_object(const Pose& p, std::size_t o, std::uint8_t* rgb) {
  Shape s;
  s.kind = kObjects[o].kind;
  s.centre = p.object_centre[o];
  s.axes = p.object_axes[o];
  s.half = kObjects[o].half;
  std::memcpy(s.rgb, kObjects[o].rgb, 3);
  drawing_ = static_cast<std::uint8_t>(o);
  draw(s, rgb);
  drawing_ = kNoObject;
}

void Renderer::shade(const Shape& s, Vec3 n, std::size_t k, std::uint8_t* rgb) const {
  const float l = 0.5f * std::max(0.0f, -dot(n, ray_[k]) * inv_ray_length_[k]) + 0.5f * std::max(0.0f, dot(n, light_));
  const float f = 0.3f + 0.7f * l;
  rgb[3 * k] = static_cast<std::uint8_t>(s.rgb[0] * f);
  rgb[3 * k + 1] = static_cast<std::uint8_t>(s.rgb[1] * f);
  rgb[3 * k + 2] = static_cast<std::uint8_t>(s.rgb[2] * f);
}

void Renderer::draw(const Shape& s, std::uint8_t* rgb) {
  // The pixels the shape can cover: for a capsule the box of its two projected ends widened by its
  // projected radius (tight for long limbs); otherwise the box of its eight projected corners.
  const auto& in = model_.rgb;
  const float fx = static_cast<float>(in.fx), fy = static_cast<float>(in.fy);
  const float pcx = static_cast<float>(in.cx), pcy = static_cast<float>(in.cy);
  float umin, umax, vmin, vmax;
  if (s.kind == ShapeKind::kCapsule) {
    const Vec3 a = to_camera(s.centre), b = to_camera(s.end);
    const float r = s.half.x;
    const float zmin = std::min(a.z, b.z) - r;
    if (zmin < 0.05f) return;  // at or behind the camera: the scene never puts anything there
    const float ua = pcx + fx * a.x / a.z, ub = pcx + fx * b.x / b.z;
    const float va = pcy + fy * a.y / a.z, vb = pcy + fy * b.y / b.z;
    const float pr = fx * r / zmin * 1.05f + 1.0f;
    umin = std::min(ua, ub) - pr, umax = std::max(ua, ub) + pr;
    vmin = std::min(va, vb) - pr, vmax = std::max(va, vb) + pr;
  } else {
    // The eight corners of the shape's oriented box (boxes, cylinders and ellipsoids all fit in theirs).
    umin = vmin = 1e9f;
    umax = vmax = -1e9f;
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner = s.centre + s.axes.ax * ((k & 1) ? s.half.x : -s.half.x) +
                          s.axes.ay * ((k & 2) ? s.half.y : -s.half.y) + s.axes.az * ((k & 4) ? s.half.z : -s.half.z);
      const Vec3 c = to_camera(corner);
      if (c.z < 0.05f) return;
      const float u = pcx + fx * c.x / c.z, v = pcy + fy * c.y / c.z;
      umin = std::min(umin, u), umax = std::max(umax, u);
      vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
    umin -= 1, vmin -= 1, umax += 1, vmax += 1;
  }
  const long u0 = std::max(0L, static_cast<long>(std::floor(umin)));
  const long u1 = std::min(static_cast<long>(kWidth) - 1, static_cast<long>(std::ceil(umax)));
  const long v0 = std::max(0L, static_cast<long>(std::floor(vmin)));
  const long v1 = std::min(static_cast<long>(kHeight) - 1, static_cast<long>(std::ceil(vmax)));
  const Vec3 o = layout_.camera;
  for (long v = v0; v <= v1; ++v) {
    for (long u = u0; u <= u1; ++u) {
      const std::size_t k = static_cast<std::size_t>(v) * kWidth + static_cast<std::size_t>(u);
      float t = 0;
      Vec3 n;
      if (intersect(s, o, ray_[k], z_[k], t, n)) {
        z_[k] = t;
        id_[k] = drawing_;
        shade(s, n, k, rgb);
      }
    }
  }
}

std::uint32_t Renderer::render(const Pose& p, std::uint64_t frame, RgbdFrame& out) {
  const auto version = static_cast<std::size_t>(p.held + 1);
  std::memcpy(z_.data(), bg_z_.data() + version * kPixels, kPixels * sizeof(float));
  std::memcpy(out.rgb, bg_rgb_.data() + version * kPixels * 3, kPixels * 3);
  std::memcpy(id_.data(), bg_id_.data() + version * kPixels, kPixels);
  if (p.held >= 0) draw_object(p, static_cast<std::size_t>(p.held), out.rgb);
  const auto capsule = [&](Vec3 a, Vec3 b, float r, std::uint8_t cr, std::uint8_t cg, std::uint8_t cb) {
    Shape s;
    s.kind = ShapeKind::kCapsule;
    s.centre = a;
    s.end = b;
    s.half = {r, r, r};
    s.rgb[0] = cr, s.rgb[1] = cg, s.rgb[2] = cb;
    draw(s, out.rgb);
  };
  // A blue shirt, skin-coloured hands and head.
  capsule(p.hip, p.neck, body_.torso_radius, 52, 78, 140);
  capsule(p.right_shoulder, p.left_shoulder, body_.arm_radius + 0.01f, 52, 78, 140);
  capsule(p.right_shoulder, p.right_elbow, body_.arm_radius, 52, 78, 140);
  capsule(p.left_shoulder, p.left_elbow, body_.arm_radius, 52, 78, 140);
  capsule(p.right_elbow, p.right_hand, body_.arm_radius * 0.85f, 224, 172, 140);
  capsule(p.left_elbow, p.left_hand, body_.arm_radius * 0.85f, 224, 172, 140);
  const auto sphere = [&](Vec3 c, float r) {
    Shape s;
    s.kind = ShapeKind::kEllipsoid;
    s.centre = c;
    s.half = {r, r, r};
    s.rgb[0] = 224, s.rgb[1] = 172, s.rgb[2] = 140;
    draw(s, out.rgb);
  };
  sphere(p.right_hand, body_.hand_radius);
  sphere(p.left_hand, body_.hand_radius);
  sphere(p.head, body_.head_radius);

  // The sensor: edge dropouts, noise growing with z^2, quantisation to 11-bit disparity.
  std::uint64_t st = scenario_->seed * 0x9E3779B97F4A7C15ull ^ (frame + 1) * 0xD1B54A32D192ED03ull;
  XorShift rng{splitmix(st) | 1};
  const float a = scenario_->noise_a_m, b = scenario_->noise_b_per_m;
  const float edge = scenario_->edge_threshold;
  const auto drop_threshold = static_cast<std::uint32_t>(scenario_->edge_dropout * 65535.0f);
  const auto hard_threshold = static_cast<std::uint32_t>(scenario_->hard_to_see_dropout * 65536.0f);
  const float disp_b = static_cast<float>(model_.disparity_b), inv_disp_a = static_cast<float>(1.0 / model_.disparity_a);
  const float min_mm = static_cast<float>(model_.min_depth_mm), max_mm = static_cast<float>(model_.max_depth_mm);
  for (std::size_t v = 0; v < kHeight; ++v) {
    for (std::size_t u = 0; u < kWidth; ++u) {
      const std::size_t k = v * kWidth + u;
      const float z = z_[k];
      const std::uint64_t r = rng.next();
      if (!(z < 100.0f)) {
        out.disparity[k] = kInvalidDisparity;
        out.depth_mm[k] = 0;
        continue;
      }
      const float zr = u + 1 < kWidth ? z_[k + 1] : z, zd = v + 1 < kHeight ? z_[k + kWidth] : z;
      const bool on_edge = std::fabs(zr - z) > edge * z || std::fabs(zd - z) > edge * z;
      const bool hard = any_hard_to_see_ && id_[k] != kNoObject && scenario_->hard_to_see[id_[k]] &&
                        static_cast<std::uint32_t>(r >> 48) < hard_threshold;
      if (hard || (on_edge && static_cast<std::uint32_t>(r & 0xffff) < drop_threshold)) {
        out.disparity[k] = kInvalidDisparity;
        out.depth_mm[k] = 0;
        continue;
      }
      const float noisy = z + (a + b * z * z) * gauss_[(r >> 16) & (capacity::kNoiseTableSize - 1)];
      // The Kinect's curve inverted: raw = (1 / z - b) / a, rounded; outside the range reads nothing.
      const float raw = (1.0f / noisy - disp_b) * inv_disp_a + 0.5f;
      const std::uint16_t d = (noisy * 1000.0f < min_mm || noisy * 1000.0f > max_mm || raw < 0.0f || raw >= 2047.0f)
                                  ? kInvalidDisparity
                                  : static_cast<std::uint16_t>(raw);
      out.disparity[k] = d;
      out.depth_mm[k] = table_.to_mm(d);  // the same table the replay converts with: identical millimetres
    }
  }
  return 0;  // the simulated sensor writes 11-bit values only (out-of-range values are injected faults)
}

}  // namespace taskrec::hal::sim

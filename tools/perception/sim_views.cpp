#include "tools/perception/sim_views.hpp"

#include <cmath>

#include "algo/objects/depth_to_points.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/fake/kitchen.hpp"
#include "hal/frame.hpp"

namespace taskrec::tools {

using hal::sim::kKitchenObjects;
using hal::sim::kObjects;
using hal::sim::Vec3;

objects::SegmenterConfig table_segmenter_config() {
  objects::SegmenterConfig c;
  c.min_cluster_points = 20;
  c.crop_min[0] = -0.9f, c.crop_max[0] = 0.9f;
  c.crop_min[1] = -1.0f, c.crop_max[1] = 1.0f;
  c.crop_min[2] = 0.5f, c.crop_max[2] = 2.1f;
  return c;
}

namespace {

double uniform(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

float footprint(int k) {  // radius of the object's footprint, m
  const auto& h = kObjects[static_cast<std::size_t>(k)].half;
  return std::sqrt(h.x * h.x + h.y * h.y);
}

}  // namespace

struct ViewGenerator::Impl {
  hal::KinectModel model;
  hal::sim::BodySpec body;
  hal::sim::Scenario scenario;
  std::vector<hal::sim::KitchenLayout> layouts;
  std::vector<std::unique_ptr<hal::sim::Renderer>> renderers;
  hal::FrameBuffers buffers;
  std::vector<float> xyz;
  objects::Segmenter segmenter{table_segmenter_config()};
  objects::ObjectRecognizer recognizer;
  std::uint64_t frame = 0;
};

ViewGenerator::ViewGenerator(int layouts, std::uint64_t seed) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scenario.seed = seed;
  m.scenario.steps = 1;
  // Camera placements: the runtime's default, one 25 cm farther back and higher, one 15 cm nearer and lower.
  const float dy[3] = {0.0f, -0.25f, 0.15f}, dz[3] = {0.0f, 0.12f, -0.08f}, pitch[3] = {0.30f, 0.36f, 0.26f};
  for (int l = 0; l < layouts && l < 3; ++l) {
    hal::sim::KitchenLayout lay;
    lay.camera.y += dy[l];
    lay.camera.z += dz[l];
    lay.camera_pitch_rad = pitch[l];
    m.layouts.push_back(lay);
    m.renderers.push_back(std::make_unique<hal::sim::Renderer>());
    m.renderers.back()->init(m.model, lay, m.body, m.scenario);
  }
  m.buffers.allocate();
  m.xyz.resize(3 * hal::kPixels);
}

ViewGenerator::~ViewGenerator() = default;

ObjectView ViewGenerator::render(int k, std::uint64_t& rng) {
  Impl& m = *impl_;
  ObjectView view;
  view.object = k;
  const std::size_t l = static_cast<std::size_t>(uniform(rng) * static_cast<double>(m.layouts.size()));
  const hal::sim::KitchenLayout& lay = m.layouts[l];
  // A free place on the table at a random yaw: the object's footprint (its rectangle, 5 x 5 sample
  // points) inside the table and 3 cm clear of every other object's footprint at home.
  const auto& hk = kObjects[static_cast<std::size_t>(k)].half;
  float x = 0, y = 0, yaw = 0;
  bool placed = false;
  for (int tries = 0; tries < 2000 && !placed; ++tries) {
    x = static_cast<float>(lay.table_x0 + (lay.table_x1 - lay.table_x0) * uniform(rng));
    y = static_cast<float>(lay.table_y0 + (lay.table_y1 - lay.table_y0) * uniform(rng));
    yaw = static_cast<float>(uniform(rng) * 2 * 3.14159265358979);
    const float cs = std::cos(yaw), sn = std::sin(yaw);
    placed = true;
    for (int i = 0; i <= 4 && placed; ++i)
      for (int j = 0; j <= 4 && placed; ++j) {
        const float lx = hk.x * (i / 2.0f - 1), ly = hk.y * (j / 2.0f - 1);
        const float px = x + cs * lx - sn * ly, py = y + sn * lx + cs * ly;
        if (px < lay.table_x0 + 0.02f || px > lay.table_x1 - 0.02f || py < lay.table_y0 + 0.02f || py > lay.table_y1 - 0.02f)
          placed = false;
        for (std::size_t o = 0; o < kKitchenObjects && placed; ++o) {
          if (static_cast<int>(o) == k) continue;
          const auto& ho = kObjects[o].half;
          placed = std::fabs(px - kObjects[o].home_x) > ho.x + 0.03f || std::fabs(py - kObjects[o].home_y) > ho.y + 0.03f;
        }
      }
  }
  (void)footprint;
  if (!placed) {
    // No free place (the 40 x 25 cm board on this crowded table): at home, turned 0 or 180 degrees, moved
    // by up to 1 cm and 1 degree.
    x = kObjects[static_cast<std::size_t>(k)].home_x + static_cast<float>(0.02 * uniform(rng) - 0.01);
    y = kObjects[static_cast<std::size_t>(k)].home_y + static_cast<float>(0.02 * uniform(rng) - 0.01);
    yaw = (uniform(rng) < 0.5 ? 0.0f : 3.14159265f) + static_cast<float>(0.035 * uniform(rng) - 0.0175);
  }
  hal::sim::Pose pose;
  const Vec3 away{0.0f, 6.0f, 1.0f};  // the person behind the wall: out of view
  pose.right_hand = pose.left_hand = pose.right_elbow = pose.left_elbow = pose.torso = away;
  pose.right_shoulder = pose.left_shoulder = pose.neck = pose.hip = pose.head = away;
  for (std::size_t o = 0; o < kKitchenObjects; ++o) pose.object_centre[o] = hal::sim::object_home(o, lay);
  const auto ku = static_cast<std::size_t>(k);
  pose.held = k;
  pose.object_centre[ku] = {x, y, lay.table_top_z + kObjects[ku].half.z};
  pose.object_axes[ku] = hal::sim::rotation_yz(0.0f, yaw);
  hal::RgbdFrame frame = m.buffers.view();
  hal::sim::Renderer& renderer = *m.renderers[l];
  renderer.render(pose, m.frame++, frame);
  const objects::Intrinsics in{static_cast<float>(m.model.rgb.fx), static_cast<float>(m.model.rgb.fy),
                               static_cast<float>(m.model.rgb.cx), static_cast<float>(m.model.rgb.cy)};
  objects::depth_to_points(frame.depth_mm, hal::kWidth, hal::kHeight, in, 0.001f, m.xyz.data());
  m.segmenter.segment(m.xyz.data(), hal::kPixels);
  const Vec3 c = renderer.to_camera(pose.object_centre[ku]);
  view.centre[0] = c.x, view.centre[1] = c.y, view.centre[2] = c.z;
  int best = -1;
  float best_d = 0.12f;
  for (std::size_t j = 0; j < m.segmenter.cluster_count(); ++j) {
    const Vec3 q = m.segmenter.cluster_at(j).centroid;
    const float d = std::sqrt((q[0] - c.x) * (q[0] - c.x) + (q[1] - c.y) * (q[1] - c.y) + (q[2] - c.z) * (q[2] - c.z));
    if (d < best_d) best_d = d, best = static_cast<int>(j);
  }
  if (best < 0) return view;
  m.recognizer.gather_organized(m.xyz.data(), frame.rgb, hal::kWidth, hal::kHeight, m.segmenter);
  view.found = m.recognizer.describe(static_cast<std::size_t>(best), view.descriptor) == Status::kOk;
  view.points = m.segmenter.cluster_at(static_cast<std::size_t>(best)).points;
  // The centre offsets, in the frame ObjectRecognizer::centre() uses.
  const objects::Plane& pl = m.segmenter.plane();
  const Vec3 q = m.segmenter.cluster_at(static_cast<std::size_t>(best)).centroid;
  const float n[3] = {pl.a, pl.b, pl.c};
  const float along = n[0] * q[0] + n[1] * q[1] + n[2] * q[2];
  float h[3] = {q[0] - along * n[0], q[1] - along * n[1], q[2] - along * n[2]};
  const float len = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  for (float& v : h) v /= len;
  const float e[3] = {c.x - q[0], c.y - q[1], c.z - q[2]};
  view.forward = e[0] * h[0] + e[1] * h[1] + e[2] * h[2];
  view.up = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
  return view;
}

}  // namespace taskrec::tools

#include "firmware_like/io/runtime_config.hpp"

#include <cmath>

#include "firmware_like/io/yaml_fields.hpp"

namespace taskrec::io {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string folder_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string resolve(const std::string& base, const std::string& p) {
  if (p.empty() || p[0] == '/') return p;
  return std::string(base).append("/").append(p);
}

bool read_intrinsics(YamlFields& f, const YamlNode* map, const char* key, hal::Intrinsics& out) {
  const YamlNode* n = map ? map->find(key) : nullptr;
  if (!n) return true;
  return f.mapping(*n, key, {"fx", "fy", "cx", "cy"}) && f.number(n, "fx", 100, 2000, out.fx) &&
         f.number(n, "fy", 100, 2000, out.fy) && f.number(n, "cx", 0, 640, out.cx) &&
         f.number(n, "cy", 0, 480, out.cy);
}

}  // namespace

bool load_runtime_config(const std::string& path, RuntimeConfig& out, std::string& error) {
  YamlNode root;
  if (!load_yaml_file(path, root, error)) return false;
  YamlFields f(path, error);
  out = RuntimeConfig{};
  out.path = path;
  const std::string base = folder_of(path);
  if (!f.mapping(root, "runtime config", {"loop", "kinect", "freenect", "sim", "model", "scenario", "perception",
                                           "person_camera", "service", "realtime"})) {
    return false;
  }
  std::string model = "kitchen.yaml", scenario = "scenarios/prepare_tea_2.yaml";
  if (!f.text(&root, "model", model) || !f.text(&root, "scenario", scenario)) return false;
  out.model = resolve(base, model);
  out.scenario = resolve(base, scenario);

  const YamlNode* loop = root.find("loop");
  if (!loop) return f.fail(root.line, "missing section `loop`");
  if (!f.mapping(*loop, "loop", {"frame_period_us", "watchdog_us", "time_jump_us", "frame_event_every", "stages"}) ||
      !f.count(loop, "frame_period_us", 1000, 1000000, out.frame_period_us) ||
      !f.count(loop, "watchdog_us", 1000, 10000000, out.watchdog_us) ||
      !f.count(loop, "time_jump_us", 1000000, 86400000000LL, out.time_jump_us) ||
      !f.count(loop, "frame_event_every", 0, 100000, out.frame_event_every)) {
    return false;
  }
  if (out.time_jump_us <= out.watchdog_us) {
    const YamlNode* j = loop->find("time_jump_us");
    return f.fail(j ? j->line : loop->line, "`time_jump_us` must be longer than `watchdog_us`");
  }
  const YamlNode* stages = loop->find("stages");
  if (!stages) return f.fail(loop->line, "missing `loop.stages` (the stage table)");
  if (!stages->is_sequence()) return f.fail(stages->line, "`stages` must be a list");
  // A loop without a stage would grab nothing and end at once with exit status 0: refused.
  if (stages->items.empty()) return f.fail(stages->line, "`stages` lists no stage: a loop of no stage grabs no frame");
  for (const YamlNode& item : stages->items) {
    StageSetting s;
    s.line = item.line;
    if (!f.mapping(item, "stages", {"name", "divider", "offset", "after", "budget_us"}) ||
        !f.text(&item, "name", s.name) || !f.count(&item, "divider", 1, 100000, s.divider) ||
        !f.count(&item, "offset", 0, 99999, s.offset) || !f.text(&item, "after", s.after) ||
        !f.count(&item, "budget_us", 1, 10000000, s.budget_us)) {
      return false;
    }
    if (s.name.empty()) return f.fail(item.line, "a stage needs a `name`");
    if (!s.after.empty()) {
      // A continuation: `offset` cycles after its stage began a sequence of work.
      const StageSetting* first = out.stage(s.after);
      if (!first || !first->after.empty()) {
        return f.fail(item.line, std::string("`after: ").append(s.after).append(
                                     "` must name a stage listed above that is not itself a continuation"));
      }
      if (s.divider != 1 || s.offset == 0) {
        return f.fail(item.line, "a stage `after` another runs `offset` (at least 1) cycles after it, with no `divider`");
      }
    } else if (s.offset >= s.divider) {
      return f.fail(item.line, "`offset` must be below `divider`");
    }
    if (out.stage(s.name)) return f.fail(item.line, std::string("stage `").append(s.name).append("` listed twice"));
    out.stages.push_back(s);
  }

  if (const YamlNode* k = root.find("kinect")) {
    auto& m = out.kinect;
    double rot[9], tr[3];
    for (int i = 0; i < 9; ++i) rot[i] = m.rotation[static_cast<std::size_t>(i)];
    for (int i = 0; i < 3; ++i) tr[i] = m.translation[static_cast<std::size_t>(i)];
    if (!f.mapping(*k, "kinect", {"rgb", "depth", "disparity_a", "disparity_b", "min_depth_mm", "max_depth_mm",
                                  "rotation", "translation_m"}) ||
        !read_intrinsics(f, k, "rgb", m.rgb) || !read_intrinsics(f, k, "depth", m.depth) ||
        !f.number(k, "disparity_a", -1, 0, m.disparity_a) || !f.number(k, "disparity_b", 0, 100, m.disparity_b) ||
        !f.number(k, "min_depth_mm", 0, 20000, m.min_depth_mm) ||
        !f.number(k, "max_depth_mm", 0, 20000, m.max_depth_mm) || !f.numbers(k, "rotation", 9, rot) ||
        !f.numbers(k, "translation_m", 3, tr)) {
      return false;
    }
    if (m.min_depth_mm >= m.max_depth_mm) return f.fail(k->line, "`min_depth_mm` must be below `max_depth_mm`");
    for (int i = 0; i < 9; ++i) m.rotation[static_cast<std::size_t>(i)] = rot[i];
    for (int i = 0; i < 3; ++i) m.translation[static_cast<std::size_t>(i)] = tr[i];
  }
  if (const YamlNode* sim = root.find("sim")) {
    hal::CameraPose& pose = out.table_camera_pose;
    double position[3] = {pose.position.x, pose.position.y, pose.position.z};
    double pitch_deg = pose.pitch_rad * 180.0 / kPi, yaw_deg = 0;
    if (!f.mapping(*sim, "sim", {"camera_position_m", "camera_pitch_deg", "camera_yaw_deg"}) ||
        !f.numbers(sim, "camera_position_m", 3, position) || !f.number(sim, "camera_pitch_deg", -80, 80, pitch_deg) ||
        !f.number(sim, "camera_yaw_deg", -180, 180, yaw_deg)) {
      return false;
    }
    pose.yaw_rad = static_cast<float>(yaw_deg * kPi / 180.0);
    if (position[1] > kSimTableNearEdgeY - 0.3) {
      return f.fail(sim->line, "`camera_position_m` must stand at least 0.3 m in front of the table (y < 0.65)");
    }
    pose.position = {static_cast<float>(position[0]), static_cast<float>(position[1]), static_cast<float>(position[2])};
    pose.pitch_rad = static_cast<float>(pitch_deg * kPi / 180.0);
  }
  if (const YamlNode* p = root.find("perception")) {
    PerceptionSettings& ps = out.perception;
    std::string gestures, objects;
    double lo[3] = {ps.workspace_min[0], ps.workspace_min[1], ps.workspace_min[2]};
    double hi[3] = {ps.workspace_max[0], ps.workspace_max[1], ps.workspace_max[2]};
    double voxel = ps.voxel_m, plane = ps.plane_distance_m, tolerance = ps.tolerance_m,
           grasp = ps.grasp_radius_m, window = ps.track_window_m, reach = ps.reach_m;
    if (!f.mapping(*p, "perception", {"gestures", "objects", "voxel_m", "plane_distance_m", "tolerance_m",
                                      "min_cluster_points", "workspace_min_m", "workspace_max_m", "recognize_per_cycle", "particles", "grasp_radius_m",
                                      "reach_m", "track_window_m", "track_stride"}) ||
        !f.text(p, "gestures", gestures) || !f.text(p, "objects", objects) ||
        !f.number(p, "voxel_m", 0.002, 0.2, voxel) || !f.number(p, "plane_distance_m", 0.001, 0.2, plane) ||
        !f.number(p, "tolerance_m", 0.002, 0.8, tolerance) ||
        !f.count(p, "min_cluster_points", 1, 1000000, ps.min_cluster_points) ||
        !f.numbers(p, "workspace_min_m", 3, lo) || !f.numbers(p, "workspace_max_m", 3, hi) ||
        !f.count(p, "recognize_per_cycle", 1, 64, ps.recognize_per_cycle) ||
        !f.count(p, "particles", 1, 4096, ps.particles) ||
        !f.number(p, "grasp_radius_m", 0.01, 1, grasp) || !f.number(p, "reach_m", 0, 1, reach) || !f.number(p, "track_window_m", 0.05, 1, window) ||
        !f.count(p, "track_stride", 1, 16, ps.track_stride)) {
      return false;
    }
    ps.gestures = resolve(base, gestures);
    ps.objects = resolve(base, objects);
    ps.voxel_m = static_cast<float>(voxel);
    ps.plane_distance_m = static_cast<float>(plane);
    ps.tolerance_m = static_cast<float>(tolerance);
    for (int a = 0; a < 3; ++a) {
      if (!(lo[a] < hi[a]) || hi[a] - lo[a] > 16.0 || hi[a] > 8.0 || lo[a] < -8.0) {
        return f.fail(p->line, "perception: `workspace_min_m` must be below `workspace_max_m` on every axis, "
                               "within [-8, 8] m and at most 16 m apart");
      }
      ps.workspace_min[a] = static_cast<float>(lo[a]);
      ps.workspace_max[a] = static_cast<float>(hi[a]);
    }
    ps.grasp_radius_m = static_cast<float>(grasp);
    ps.reach_m = static_cast<float>(reach);
    ps.track_window_m = static_cast<float>(window);
  }
  if (const YamlNode* pc = root.find("person_camera")) {
    PersonCamera& c = out.person_camera;
    double position[3] = {c.position.x, c.position.y, c.position.z};
    double yaw_deg = 0, pitch_deg = 0;
    if (!f.mapping(*pc, "person_camera", {"device_index", "position_m", "yaw_deg", "pitch_deg"}) ||
        !f.count(pc, "device_index", 0, 15, c.device_index) || !f.numbers(pc, "position_m", 3, position) ||
        !f.number(pc, "yaw_deg", -180, 180, yaw_deg) || !f.number(pc, "pitch_deg", -80, 80, pitch_deg)) {
      return false;
    }
    c.present = true;
    c.position = {static_cast<float>(position[0]), static_cast<float>(position[1]), static_cast<float>(position[2])};
    c.yaw_rad = static_cast<float>(yaw_deg * kPi / 180.0);
    c.pitch_rad = static_cast<float>(pitch_deg * kPi / 180.0);
  }
  if (const YamlNode* fr = root.find("freenect")) {
    if (!f.mapping(*fr, "freenect", {"device_index", "reconnect_every", "background_frames"}) ||
        !f.count(fr, "device_index", 0, 15, out.device_index) ||
        !f.count(fr, "reconnect_every", 1, 100000, out.reconnect_every) ||
        !f.count(fr, "background_frames", 0, 1000, out.background_frames)) {
      return false;
    }
  }
  if (const YamlNode* rt = root.find("realtime")) {
    RuntimeConfig::Realtime& r = out.realtime;
    int enabled = r.enabled, required = r.required;
    if (!f.mapping(*rt, "realtime", {"enabled", "priority", "cpu", "stack_prefault_kib", "required"}) ||
        !f.count(rt, "enabled", 0, 1, enabled) || !f.count(rt, "priority", 1, 99, r.priority) ||
        !f.count(rt, "cpu", -1, 1023, r.cpu) || !f.count(rt, "stack_prefault_kib", 0, 8192, r.stack_prefault_kib) ||
        !f.count(rt, "required", 0, 1, required)) {
      return false;
    }
    r.enabled = enabled != 0;
    r.required = required != 0;
  }
  if (const YamlNode* sv = root.find("service")) {
    double watchdog_s = 0;
    if (!f.mapping(*sv, "service", {"watchdog_s"}) || !f.number(sv, "watchdog_s", 0.5, 600, watchdog_s)) return false;
    out.service_watchdog_us = static_cast<std::int64_t>(watchdog_s * 1e6);
    if (out.service_watchdog_us < 4 * out.frame_period_us) {
      return f.fail(sv->line, "`service.watchdog_s` must be at least four frame periods, so that the loop can kick "
                              "it twice within the interval");
    }
  }
  return true;
}

objects::SegmenterConfig segmenter_config(const PerceptionSettings& ps) {
  objects::SegmenterConfig sc;
  sc.voxel_m = ps.voxel_m;
  sc.plane_distance_m = ps.plane_distance_m;
  sc.tolerance_m = ps.tolerance_m;
  sc.min_cluster_points = ps.min_cluster_points;
  sc.crop_min = ps.workspace_min;
  sc.crop_max = ps.workspace_max;
  sc.max_height_m = 0.6f;  // taller than the tallest kitchen object (the 27 cm boiler), lower than a person
  // The organised path voxelizes only the band above the table inside the workspace crop: the objects, the
  // table's edge and an arm reaching in, a few thousand voxels at 1 cm (5,759 on PCL's cluttered milk
  // frame, without a crop). 2^16 is more than ten times that; the buffers then take about 5 MB instead of
  // 22 MB for the whole-frame bound. A frame with more is a counted perception fault, not a crash.
  sc.max_voxels = 1u << 16;
  return sc;
}

}  // namespace taskrec::io

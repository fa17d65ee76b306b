#include "tools/perception/recording_views.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "algo/objects/depth_to_points.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "hal/frame.hpp"
#include "hal/replay/labels.hpp"
#include "hal/replay/replay_recording.hpp"

namespace taskrec::tools {

namespace {

float squared(const float* a, const float* b) {
  const float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// The point of pixel (u, v) of an organised frame, or of the nearest pixel with a reading within
// kPixelSearch (a click on a depth edge or a speckle hole). false when there is none.
bool pixel_point(const std::vector<float>& xyz, int u, int v, float* out) {
  int best = -1, best_d = std::numeric_limits<int>::max();
  for (int dv = -kPixelSearch; dv <= kPixelSearch; ++dv) {
    for (int du = -kPixelSearch; du <= kPixelSearch; ++du) {
      const int uu = u + du, vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= static_cast<int>(hal::kWidth) || vv >= static_cast<int>(hal::kHeight)) continue;
      const int k = vv * static_cast<int>(hal::kWidth) + uu;
      if (!std::isfinite(xyz[3 * static_cast<std::size_t>(k) + 2])) continue;
      if (du * du + dv * dv < best_d) best_d = du * du + dv * dv, best = k;
    }
  }
  if (best < 0) return false;
  for (int c = 0; c < 3; ++c) out[c] = xyz[3 * static_cast<std::size_t>(best) + static_cast<std::size_t>(c)];
  return true;
}

struct Perception {
  objects::Segmenter segmenter;
  objects::ObjectRecognizer recognizer;
  hal::FrameBuffers buffers;
  std::vector<float> xyz;
  explicit Perception(const objects::SegmenterConfig& sc)
      : segmenter(sc), recognizer(sc.max_voxels), xyz(3 * hal::kPixels) {
    buffers.allocate();
  }
};

}  // namespace

std::vector<LabelledView> views_from_recordings(const std::vector<std::string>& dirs,
                                                const io::RuntimeConfig& config) {
  const objects::SegmenterConfig sc = io::segmenter_config(config.perception);
  if (objects::Segmenter::validate(sc) != Status::kOk)
    throw std::runtime_error(config.path + ": perception: the segmentation settings are out of range");
  auto p = std::make_unique<Perception>(sc);
  const hal::Intrinsics& k = config.kinect.rgb;
  const objects::Intrinsics in{static_cast<float>(k.fx), static_cast<float>(k.fy), static_cast<float>(k.cx),
                               static_cast<float>(k.cy)};
  std::vector<LabelledView> out;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error(dir + ": not a recording folder");
    hal::ReplayRecording replay(dir, config.kinect, nullptr);
    if (replay.open() != hal::HalStatus::kOk) throw std::runtime_error(replay.last_error());
    const std::vector<std::uint64_t> frames = replay.frame_numbers();
    hal::RecordingLabels labels;
    std::string error;
    if (hal::read_labels(dir, frames, labels, error) != hal::HalStatus::kOk) throw std::runtime_error(error);
    const std::string views_path = dir + "/objects.txt";
    if (!labels.has_views) throw std::runtime_error(views_path + ": absent (the labelled object views, docs/hal.md)");
    if (labels.views.empty()) throw std::runtime_error(views_path + ": labels no object view");
    std::multimap<std::uint64_t, const hal::ObjectView*> by_frame;
    for (const hal::ObjectView& v : labels.views) by_frame.emplace(v.frame, &v);
    hal::RgbdFrame f = p->buffers.view();
    for (std::size_t i = 0; i < frames.size() && !by_frame.empty(); ++i) {
      if (replay.grab(f) != hal::HalStatus::kOk) throw std::runtime_error(replay.last_error());
      const auto [first, last] = by_frame.equal_range(f.number);
      if (first == last) continue;
      objects::depth_to_points(f.depth_mm, hal::kWidth, hal::kHeight, in, 0.001f, p->xyz.data());
      objects::Segmenter& seg = p->segmenter;
      Status s = seg.organized_plane(p->xyz.data(), hal::kWidth, hal::kHeight, /*track=*/false);
      if (s == Status::kOk) s = seg.voxelize_above(p->xyz.data(), hal::kWidth, hal::kHeight);
      if (s == Status::kOk) s = seg.cluster();
      if (s == Status::kOk)
        s = p->recognizer.gather_organized(p->xyz.data(), f.has_rgb ? f.rgb : nullptr, hal::kWidth, hal::kHeight, seg);
      for (auto it = first; it != last; ++it) {
        const hal::ObjectView& v = *it->second;
        const std::string where = views_path + ":" + std::to_string(v.line);
        if (s != Status::kOk) {
          throw std::runtime_error(where + ": frame " + std::to_string(v.frame) + " does not segment (" +
                                   to_string(s) + ")");
        }
        float q[3] = {v.x, v.y, v.z};
        const std::string what = v.pixel ? "pixel (" + std::to_string(v.u) + ", " + std::to_string(v.v) + ")"
                                         : "point (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
                                               std::to_string(v.z) + ")";
        if (v.pixel && !pixel_point(p->xyz, v.u, v.v, q)) {
          throw std::runtime_error(where + ": " + what + " of frame " + std::to_string(v.frame) +
                                   " has no depth reading within " + std::to_string(kPixelSearch) + " pixels");
        }
        // The cluster whose nearest downsampled point is nearest the label.
        int best = -1;
        float best_d = std::numeric_limits<float>::infinity();
        for (std::size_t c = 0; c < seg.cluster_count(); ++c) {
          const float* pts = p->recognizer.cluster_points(c);
          for (std::size_t j = 0; j < p->recognizer.cluster_size(c); ++j) {
            const float d = squared(pts + 3 * j, q);
            if (d < best_d) best_d = d, best = static_cast<int>(c);
          }
        }
        const float reach = v.pixel ? kPixelReach : kPointReach;
        if (best < 0 || std::sqrt(best_d) > reach) {
          const std::string nearest = best < 0 ? "the frame has no cluster"
                                               : "the nearest cluster is " +
                                                     std::to_string(static_cast<int>(std::lround(std::sqrt(best_d) * 100))) +
                                                     " cm away";
          throw std::runtime_error(where + ": " + what + " of frame " + std::to_string(v.frame) + " is on no cluster (" +
                                   nearest + ", " + std::to_string(seg.cluster_count()) + " clusters)");
        }
        LabelledView lv;
        lv.label = v.label;
        lv.where = where;
        lv.recording = dir;
        lv.frame = v.frame;
        lv.points = seg.cluster_at(static_cast<std::size_t>(best)).points;
        if (p->recognizer.describe(static_cast<std::size_t>(best), lv.descriptor) != Status::kOk)
          throw std::runtime_error(where + ": the cluster under the label cannot be described");
        out.push_back(std::move(lv));
      }
      by_frame.erase(first, last);
    }
  }
  return out;
}

}  // namespace taskrec::tools

// The `objects` suite: the table-top segmentation (voxel grid, plane, clusters) per frame on real Kinect
// frames from ../shared/data, each stage's median and the whole's median, 10th and 90th percentiles, with heap
// allocations per frame; and depth to points on a 640x480 depth image.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "algo/objects/depth_to_points.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "algo/objects/tracker.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "tools/bench/bench.hpp"
#include "tools/perception/point_cloud.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

namespace taskrec::bench {

namespace {

using clock_type = std::chrono::steady_clock;

double us(clock_type::time_point a, clock_type::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Repeats `frame` for `seconds` (at least 20 times) after two warm-up calls; the times of each call.
template <typename Frame>
std::vector<double> time_frames(double seconds, Frame&& frame) {
  frame();
  frame();
  std::vector<double> t;
  t.reserve(1 << 16);
  const auto start = clock_type::now();
  while (t.size() < 20 || (us(start, clock_type::now()) < seconds * 1e6 && t.size() < (1u << 16))) {
    const auto a = clock_type::now();
    frame();
    t.push_back(us(a, clock_type::now()));
  }
  return t;
}

// `track`: the plane by track_plane() (kept from the previous frame while it fits, Algorithm 1's
// segment_table on the first cycle only) instead of fit_plane() on every frame.
void segmentation(const Options& o, const std::string& name, const tools::PointCloud& cloud, bool track) {
  objects::Segmenter seg(objects::SegmenterConfig{});
  std::vector<double> tv, tp, tc;
  tv.reserve(1 << 16);
  tp.reserve(1 << 16);
  tc.reserve(1 << 16);
  std::size_t frames = 0, allocations = 0;
  const std::vector<double> total = time_frames(o.seconds, [&] {
    const std::size_t before = allocation_count();
    const auto t0 = clock_type::now();
    seg.voxelize(cloud.xyz.data(), cloud.size());
    const auto t1 = clock_type::now();
    if (track)
      seg.track_plane();
    else
      seg.fit_plane();
    const auto t2 = clock_type::now();
    seg.cluster();
    const auto t3 = clock_type::now();
    allocations += allocation_count() - before;
    ++frames;
    if (tv.size() < tv.capacity()) {
      tv.push_back(us(t0, t1));
      tp.push_back(us(t1, t2));
      tc.push_back(us(t2, t3));
    }
  });
  const double per_frame = static_cast<double>(allocations) / static_cast<double>(frames);
  if (o.json) {
    std::printf("{\"suite\":\"objects\",\"case\":\"segmentation\",\"frame\":\"%s\",\"input_points\":%u,"
                "\"downsampled_points\":%u,\"clusters\":%zu,\"voxel_us\":%.1f,\"plane_us\":%.1f,\"cluster_us\":%.1f,"
                "\"total_median_us\":%.1f,\"total_p10_us\":%.1f,\"total_p90_us\":%.1f,\"allocations_per_frame\":%.3g,"
                "\"frames\":%zu}\n",
                name.c_str(), seg.counts().input_points, seg.counts().downsampled_points, seg.cluster_count(),
                quantile(tv, 0.5), quantile(tp, 0.5), quantile(tc, 0.5), quantile(total, 0.5), quantile(total, 0.1),
                quantile(total, 0.9), per_frame, total.size());
  } else {
    std::printf("%-48s %7u %6u %4zu %8.1f %8.1f %8.1f %9.1f %9.1f %9.1f %8.3g %7zu\n", name.c_str(),
                seg.counts().input_points, seg.counts().downsampled_points, seg.cluster_count(), quantile(tv, 0.5),
                quantile(tp, 0.5), quantile(tc, 0.5), quantile(total, 0.5), quantile(total, 0.1), quantile(total, 0.9),
                per_frame, total.size());
  }
  std::fflush(stdout);
}

// Recognition (colours gathered, every cluster described and classified) and tracking (one particle-filter
// step over the downsampled cloud, following the largest cluster) on a segmented frame.
void recognition_and_tracking(const Options& o, const std::string& name, const tools::PointCloud& cloud) {
  const std::string path = std::string(TASKREC_SOURCE_DIR) + "/config/objects_svm.yaml";
  objects::ObjectModel model;
  std::string error;
  if (!io::load_objects_model(path, model, error)) {
    std::cerr << "taskrec-bench: objects: " << error << ": no recognition figures\n";
    return;
  }
  auto seg = std::make_unique<objects::Segmenter>(objects::SegmenterConfig{});
  auto rec = std::make_unique<objects::ObjectRecognizer>();
  if (rec->configure(model) != Status::kOk) return;
  seg->segment(cloud.xyz.data(), cloud.size());
  if (seg->cluster_count() == 0) return;
  const std::uint8_t* rgb = cloud.has_rgb ? cloud.rgb.data() : nullptr;
  float descriptor[objects::kDescriptorLength];
  objects::ClassProbability best[3];
  std::size_t allocations = 0, frames = 0;
  const std::vector<double> t_rec = time_frames(o.seconds, [&] {
    const std::size_t before = allocation_count();
    rec->gather(cloud.xyz.data(), rgb, cloud.size(), *seg);
    for (std::size_t k = 0; k < seg->cluster_count(); ++k) {
      rec->describe(k, descriptor);
      rec->classify(descriptor, best, 3);
    }
    allocations += allocation_count() - before;
    ++frames;
  });
  const double rec_allocs = static_cast<double>(allocations) / static_cast<double>(frames);
  rec->gather(cloud.xyz.data(), rgb, cloud.size(), *seg);
  const std::vector<double> t_classify = time_frames(o.seconds / 4, [&] { rec->classify(descriptor, best, 3); });
  auto tracker = std::make_unique<objects::Tracker>();
  float centre[3];
  rec->centre(0, -1, centre);
  tracker->init(centre, rec->cluster_points(0), rec->cluster_size(0), centre);
  objects::TrackEstimate est;
  allocations = frames = 0;
  const std::vector<double> t_track = time_frames(o.seconds, [&] {
    const std::size_t before = allocation_count();
    tracker->step(seg->downsampled(), seg->counts().downsampled_points, centre, est);
    allocations += allocation_count() - before;
    ++frames;
  });
  const double track_allocs = static_cast<double>(allocations) / static_cast<double>(frames);
  if (o.json) {
    std::printf("{\"suite\":\"objects\",\"case\":\"recognition\",\"frame\":\"%s\",\"clusters\":%zu,"
                "\"gather_describe_classify_all_median_us\":%.1f,\"classify_one_median_us\":%.2f,"
                "\"support_vectors\":%zu,\"allocations_per_frame\":%.3g}\n",
                name.c_str(), seg->cluster_count(), quantile(t_rec, 0.5), quantile(t_classify, 0.5),
                model.svm.support_count(), rec_allocs);
    std::printf("{\"suite\":\"objects\",\"case\":\"tracking\",\"frame\":\"%s\",\"particles\":%zu,"
                "\"template_points\":%zu,\"cloud_points\":%u,\"step_median_us\":%.1f,\"step_p90_us\":%.1f,"
                "\"allocations_per_frame\":%.3g}\n",
                name.c_str(), tracker->config().particles, tracker->template_size(), seg->counts().downsampled_points,
                quantile(t_track, 0.5), quantile(t_track, 0.9), track_allocs);
  } else {
    std::printf("\nrecognition, %s: %zu clusters gathered, described and classified in %.1f us median "
                "(one classification %.2f us, %zu support vectors), %.3g allocations per frame\n",
                name.c_str(), seg->cluster_count(), quantile(t_rec, 0.5), quantile(t_classify, 0.5),
                model.svm.support_count(), rec_allocs);
    std::printf("tracking, %s: %zu particles, %zu template points over %u points: %.1f us median, %.1f us p90, "
                "%.3g allocations per frame\n",
                name.c_str(), tracker->config().particles, tracker->template_size(), seg->counts().downsampled_points,
                quantile(t_track, 0.5), quantile(t_track, 0.9), track_allocs);
  }
  std::fflush(stdout);
}

}  // namespace

int run_objects(const Options& o) {
  // The shared real-data folder: $TASKREC_SHARED_DATA, else ../shared/data beside the source tree.
  const char* env = std::getenv("TASKREC_SHARED_DATA");
  const std::string data = env && *env ? std::string(env) : std::string(TASKREC_SOURCE_DIR) + "/../shared/data";
  const std::string scene = data + "/pcl_kinect_tabletop/milk_cartoon_all_small_clorox";
  const std::string grabber = data + "/pcl_grabber_sequence/frame_20121214T142255.814212";
  if (!std::filesystem::exists(scene + ".pcd")) {
    std::cerr << "taskrec-bench: objects: " << scene << ".pcd is absent: no real frame to measure\n";
    return 0;
  }
  if (!o.json) {
    std::printf("segmentation per frame (1 cm voxels, 1 cm plane distance, 2 cm tolerance), microseconds\n");
    // total p10: a frame that the other jobs on the machine did not preempt, for runs on a loaded machine.
    std::printf("%-48s %7s %6s %4s %8s %8s %8s %9s %9s %9s %8s %7s\n", "frame", "points", "voxels", "clus", "voxel",
                "plane", "cluster", "total", "total p10", "total p90", "allocs", "frames");
  }
  for (const std::string& pcd : {scene + ".pcd", grabber + ".pcd"}) {
    if (!std::filesystem::exists(pcd)) continue;
    tools::PointCloud cloud;
    std::string error;
    if (!tools::read_pcd(pcd, cloud, error)) {
      std::cerr << "taskrec-bench: " << error << "\n";
      return 2;
    }
    const std::string name = std::filesystem::path(pcd).filename().string();
    segmentation(o, name, cloud, false);
    segmentation(o, name + " (plane kept)", cloud, true);
    if (pcd == scene + ".pcd") recognition_and_tracking(o, name, cloud);
  }
  // Depth to points: the milk scene's depth image, 640 x 480.
  const std::string png = scene + "_depth_mm.png";
  tools::PointCloud depth_cloud;
  std::string error;
  if (std::filesystem::exists(png) &&
      tools::read_depth_image(png, objects::Intrinsics{525, 525, 319.5f, 239.5f}, depth_cloud, error)) {
    // The image again as 16-bit millimetres (z was written from it exactly).
    std::vector<std::uint16_t> depth(depth_cloud.size());
    for (std::size_t i = 0; i < depth.size(); ++i) {
      const float z = depth_cloud.xyz[3 * i + 2];
      depth[i] = z == z ? static_cast<std::uint16_t>(z * 1000.0f + 0.5f) : 0;
    }
    std::vector<float> xyz(3 * depth.size());
    std::size_t allocations = 0, frames = 0;
    const std::vector<double> t = time_frames(o.seconds, [&] {
      const std::size_t before = allocation_count();
      objects::depth_to_points(depth.data(), 640, 480, objects::Intrinsics{525, 525, 319.5f, 239.5f}, 0.001f,
                               xyz.data());
      allocations += allocation_count() - before;
      ++frames;
    });
    const double allocs = static_cast<double>(allocations) / static_cast<double>(frames);
    if (o.json) {
      std::printf("{\"suite\":\"objects\",\"case\":\"depth_to_points\",\"pixels\":307200,\"median_us\":%.1f,"
                  "\"allocations_per_frame\":%.3g,\"frames\":%zu}\n",
                  quantile(t, 0.5), allocs, t.size());
    } else {
      std::printf("\ndepth to points, 640x480: %.1f us median, %.3g allocations per frame, %zu frames\n",
                  quantile(t, 0.5), allocs, t.size());
    }
  }
  return 0;
}

}  // namespace taskrec::bench

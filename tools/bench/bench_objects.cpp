// The `objects` suite: the table-top segmentation per frame on real Kinect frames from ../shared/data, the
// previous (unorganised) path and the organised one interleaved, each step's median and the whole's median,
// 10th and 90th percentiles and their ratio, with heap allocations per frame; the organised path against
// PCL's pipeline in the same run (when taskrec-pcl-reference is built); recognition per cluster and a
// tracker step; and depth to points on a 640x480 depth image.
#include <algorithm>
#include <array>
#include <cmath>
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

// This executable's path, to find the PCL reference beside it.
std::string self_path() {
  std::error_code error;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::string(".") : p.string();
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

// One way of segmenting a frame: its three steps, timed one by one.
struct Path {
  const char* name;
  objects::Segmenter seg;
  std::vector<double> t1, t2, t3, total;
  std::size_t allocations = 0, frames = 0;
  explicit Path(const char* n, const objects::SegmenterConfig& c) : name(n), seg(c) {
    for (auto* v : {&t1, &t2, &t3, &total}) v->reserve(1 << 15);
  }
};

// The frame's segmentation three ways, interleaved frame by frame so that the machine's load falls on
// all alike:
//   previous: voxelize / fit_plane / cluster, the unorganised path (every point voxelized, RANSAC on the
//             voxel grid, the sorted sweep over all neighbour pairs): what ran on every frame before;
//   organised: organized_plane / voxelize_above / cluster (the plane from a pixel sample, only the points
//             above the table voxelized, clusters joined along pixel neighbours);
//   organised, plane kept: the same with the previous frame's plane verified (the loop's case).
// The columns are each step's median (for the organised path: plane, then voxel, then cluster), the
// whole frame's median, 10th and 90th percentiles, and the previous path's median over this one's.
void segmentation(const Options& o, const std::string& name, const tools::PointCloud& cloud,
                  double& organised_median) {
  objects::SegmenterConfig config;
  auto previous = std::make_unique<Path>("previous (unorganised)", config);
  auto organised = std::make_unique<Path>("organised", config);
  auto kept = std::make_unique<Path>("organised, plane kept", config);
  const float* xyz = cloud.xyz.data();
  const auto frame = [&](Path& p, int way) {
    const std::size_t before = allocation_count();
    const auto t0 = clock_type::now();
    if (way == 0) p.seg.voxelize(xyz, cloud.size());
    else p.seg.organized_plane(xyz, cloud.width, cloud.height, way == 2);
    const auto t1 = clock_type::now();
    if (way == 0) p.seg.fit_plane();
    else p.seg.voxelize_above(xyz, cloud.width, cloud.height);
    const auto t2 = clock_type::now();
    p.seg.cluster();
    const auto t3 = clock_type::now();
    p.allocations += allocation_count() - before;
    ++p.frames;
    if (p.total.size() < p.total.capacity()) {
      p.t1.push_back(us(t0, t1));
      p.t2.push_back(us(t1, t2));
      p.t3.push_back(us(t2, t3));
      p.total.push_back(us(t0, t3));
    }
  };
  time_frames(o.seconds, [&] {
    frame(*previous, 0);
    frame(*organised, 1);
    frame(*kept, 2);
  });
  const double base = quantile(previous->total, 0.5);
  for (Path* p : {previous.get(), organised.get(), kept.get()}) {
    const objects::SegmentationCounts& n = p->seg.counts();
    const double per_frame = static_cast<double>(p->allocations) / static_cast<double>(p->frames);
    const double median = quantile(p->total, 0.5);
    const std::string label = name + ": " + p->name;
    if (o.json) {
      std::printf("{\"suite\":\"objects\",\"case\":\"segmentation\",\"frame\":\"%s\",\"path\":\"%s\",\"input_points\":%u,"
                  "\"downsampled_points\":%u,\"clusters\":%zu,\"step1_us\":%.1f,\"step2_us\":%.1f,\"step3_us\":%.1f,"
                  "\"total_median_us\":%.1f,\"total_p10_us\":%.1f,\"total_p90_us\":%.1f,\"previous_over_this\":%.2f,"
                  "\"allocations_per_frame\":%.3g,\"frames\":%zu}\n",
                  name.c_str(), p->name, n.input_points, n.downsampled_points, p->seg.cluster_count(),
                  quantile(p->t1, 0.5), quantile(p->t2, 0.5), quantile(p->t3, 0.5), median,
                  quantile(p->total, 0.1), quantile(p->total, 0.9), base / median, per_frame, p->total.size());
    } else {
      std::printf("%-62s %7u %6u %4zu %8.1f %8.1f %8.1f %9.1f %9.1f %9.1f %6.2fx %6.3g %6zu\n", label.c_str(),
                  n.input_points, n.downsampled_points, p->seg.cluster_count(), quantile(p->t1, 0.5),
                  quantile(p->t2, 0.5), quantile(p->t3, 0.5), median, quantile(p->total, 0.1),
                  quantile(p->total, 0.9), base / median, per_frame, p->total.size());
    }
  }
  organised_median = quantile(organised->total, 0.5);
  std::fflush(stdout);
}

// PCL 1.13's pipeline on the same frame (taskrec-pcl-reference, built beside this binary when
// libpcl-dev is installed): its median total and its clusters of at least `min_points`. False when the
// reference is not there or did not run.
struct PclRun {
  double total_us = 0;
  std::vector<std::array<float, 3>> centroids;
};

bool run_pcl(const std::string& exe, const std::string& pcd, int repeat, std::uint32_t min_points, PclRun& out) {
  const std::string command = "'" + exe + "' '" + pcd + "' --repeat " + std::to_string(repeat) + " --min-points " +
                              std::to_string(min_points) + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return false;
  std::string text;
  char buffer[4096];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, got);
  if (pclose(pipe) != 0) return false;
  const std::size_t total = text.find("\"total\":");
  if (total == std::string::npos) return false;
  out.total_us = std::strtod(text.c_str() + total + 8, nullptr);
  out.centroids.clear();
  for (std::size_t at = text.find("\"centroid\":["); at != std::string::npos; at = text.find("\"centroid\":[", at + 1)) {
    std::array<float, 3> c{};
    const char* q = text.c_str() + at + 12;
    for (int a = 0; a < 3; ++a) {
      char* stop = nullptr;
      c[static_cast<std::size_t>(a)] = std::strtof(q, &stop);
      q = stop + 1;  // past the comma
    }
    out.centroids.push_back(c);
  }
  return true;
}

// Every cluster of one set has a cluster of the other within `within` metres, both ways.
bool clusters_match(const std::vector<std::array<float, 3>>& a, const std::vector<std::array<float, 3>>& b,
                    double within, double& worst) {
  worst = 0;
  const auto one_way = [&](const std::vector<std::array<float, 3>>& from, const std::vector<std::array<float, 3>>& to) {
    for (const auto& p : from) {
      double best = 1e9;
      for (const auto& q : to) {
        const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
        best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
      worst = std::max(worst, best);
    }
  };
  one_way(a, b);
  one_way(b, a);
  return worst < within && !a.empty() && !b.empty();
}

// The organised segmentation against PCL in one run: PCL's pipeline three times between rounds of ours
// (each of a third of the time), the median of each; and the clusters of at least 300 points of both.
void against_pcl(const Options& o, const std::string& name, const std::string& pcd, const tools::PointCloud& cloud) {
  const std::string exe = (std::filesystem::path(self_path()).parent_path() / "taskrec-pcl-reference").string();
  if (!std::filesystem::exists(exe)) {
    std::printf("%s: PCL comparison skipped (%s is absent: it is built where libpcl-dev is installed)\n",
                name.c_str(), exe.c_str());
    return;
  }
  objects::SegmenterConfig config;
  config.min_cluster_points = 300;
  auto seg = std::make_unique<objects::Segmenter>(config);
  std::vector<double> ours, pcl;
  ours.reserve(1 << 15);
  PclRun run;
  // PCL's pipeline takes tens of milliseconds a frame: 10 repeats a round for a figure, 1 for a smoke run.
  const int repeat = o.seconds >= 1.0 ? 10 : 1;
  for (int round = 0; round < 3; ++round) {
    const std::vector<double> t = time_frames(o.seconds / 3, [&] {
      seg->segment_organized(cloud.xyz.data(), cloud.width, cloud.height);
    });
    ours.insert(ours.end(), t.begin(), t.end());
    if (!run_pcl(exe, pcd, repeat, config.min_cluster_points, run)) {
      std::printf("%s: PCL comparison skipped (%s did not run)\n", name.c_str(), exe.c_str());
      return;
    }
    pcl.push_back(run.total_us);
  }
  std::vector<std::array<float, 3>> mine;
  for (std::size_t k = 0; k < seg->cluster_count(); ++k) {
    const objects::Cluster& c = seg->cluster_at(k);
    mine.push_back({c.centroid[0], c.centroid[1], c.centroid[2]});
  }
  double worst = 0;
  const bool match = clusters_match(mine, run.centroids, 0.03, worst);
  const double a = quantile(ours, 0.5), b = quantile(pcl, 0.5);
  if (o.json) {
    std::printf("{\"suite\":\"objects\",\"case\":\"against_pcl\",\"frame\":\"%s\",\"organised_median_us\":%.1f,"
                "\"pcl_median_us\":%.1f,\"pcl_over_organised\":%.1f,\"clusters\":%zu,\"pcl_clusters\":%zu,"
                "\"clusters_within_3cm_both_ways\":%s,\"worst_cluster_distance_m\":%.4f}\n",
                name.c_str(), a, b, b / a, mine.size(), run.centroids.size(), match ? "true" : "false", worst);
  } else {
    std::printf("%s against PCL 1.13 (clusters of >= 300 points): organised %.1f us, PCL %.1f us median (of 3 runs "
                "of %d, between ours): %.1fx; clusters %zu vs %zu, %s within 3 cm both ways (farthest %.1f cm)\n",
                name.c_str(), a, b, repeat, b / a, mine.size(), run.centroids.size(), match ? "all" : "NOT all", 100 * worst);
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
  const Vec3 centre = rec->centre(0, -1);
  tracker->init(centre, rec->cluster_points(0), rec->cluster_size(0), &centre);
  objects::TrackEstimate est;
  allocations = frames = 0;
  const std::vector<double> t_track = time_frames(o.seconds, [&] {
    const std::size_t before = allocation_count();
    tracker->step(seg->downsampled(), seg->counts().downsampled_points, &centre, est);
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
    std::printf("\nrecognition, %s: %zu clusters gathered, described and classified in %.1f us median, %.1f us "
                "per cluster (one classification %.2f us, %zu support vectors), %.3g allocations per frame\n",
                name.c_str(), seg->cluster_count(), quantile(t_rec, 0.5),
                quantile(t_rec, 0.5) / static_cast<double>(seg->cluster_count()), quantile(t_classify, 0.5),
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
    std::printf("segmentation per frame (1 cm voxels, 1 cm plane distance, 2 cm tolerance), microseconds; the three\n"
                "ways interleaved frame by frame. Steps: previous = voxel, plane, cluster; organised = plane (from\n"
                "a pixel sample), voxel (points above the table only), cluster (along pixel neighbours)\n");
    // total p10: a frame that the other jobs on the machine did not preempt, for runs on a loaded machine.
    std::printf("%-62s %7s %6s %4s %8s %8s %8s %9s %9s %9s %7s %6s %6s\n", "frame: path", "points", "voxels", "clus",
                "step 1", "step 2", "step 3", "total", "total p10", "total p90", "ratio", "allocs", "frames");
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
    double organised = 0;
    segmentation(o, name, cloud, organised);
    against_pcl(o, name, pcd, cloud);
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

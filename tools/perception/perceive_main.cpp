// taskrec-perceive FILE [--intrinsics fx,fy,cx,cy] [--repeat R] [--voxel M] [--plane-dist M] [--tolerance M]
//                       [--min-points N] [--model FILE|none] [--record DIR]
// Runs the table-top segmentation on one frame (a PCD file, or a 16-bit depth image in millimetres) and
// prints one JSON object. With a model (--model, default config/objects_svm.yaml when it exists) every
// cluster is described and classified: `label` and `p` are the most probable class and its probability,
// `describe` and `classify` the median times over all clusters of a repeat (`describe` includes `gather`,
// the colours of the input points into the clusters' voxels, over `gathered_points` points: an organised
// frame's clusters' image boxes, else the whole cloud); without one they are null.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/events/json_writer.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/frame.hpp"
#include "hal/replay/recording_writer.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/perception/point_cloud.hpp"

namespace {

const char* kUsage =
    "usage: taskrec-perceive FILE [--intrinsics fx,fy,cx,cy] [--repeat R] [--voxel M] [--plane-dist M]\n"
    "                        [--tolerance M] [--min-points N] [--model FILE|none] [--record DIR]\n"
    "  FILE: a .pcd (ascii, binary, binary_compressed) or a 16-bit depth PNG/TIFF in mm (needs --intrinsics)\n"
    "  --record DIR: also write the frame (an organised 640x480 PCD with colour) as a one-frame recording\n";

int bad(const std::string& what) {
  std::cerr << "taskrec-perceive: " << what << "\n" << kUsage;
  return 2;
}


double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The organised cloud as frame 0 of a recording in fakenect's format (source kinect, the disparity already
// in colour pixels): depth from z through the Kinect's disparity curve, as the sensor would have measured it.
// Returns 0, or 1 with `error` when it cannot be written, 2 when the folder holds a recording already.
int record_frame(const taskrec::tools::PointCloud& cloud, const std::string& dir, std::string& error) {
  using namespace taskrec;
  hal::FrameBuffers buffers;
  buffers.allocate();
  hal::RgbdFrame f = buffers.view();
  const hal::KinectModel model;
  for (std::size_t k = 0; k < hal::kPixels; ++k) {
    const float z = cloud.xyz[3 * k + 2];
    // raw = (1 / z - b) / a, rounded; no reading outside the 11-bit range.
    const double raw = std::isfinite(z) && z > 0 ? (1.0 / z - model.disparity_b) / model.disparity_a : -1.0;
    f.disparity[k] = raw >= 0 && raw < 2047 ? static_cast<std::uint16_t>(std::lround(raw)) : hal::kInvalidDisparity;
  }
  std::copy(cloud.rgb.begin(), cloud.rgb.end(), f.rgb);
  f.has_rgb = true;
  f.disparity_registered = true;
  f.number = 0;
  f.time_us = 0;
  hal::RecordingWriter w;
  hal::RecordingInfo info;
  info.source = "kinect";
  info.disparity_registered = true;
  if (!w.open(dir, info, error)) return w.refused_existing() ? 2 : 1;
  if (w.write(f, nullptr, nullptr) != hal::HalStatus::kOk) {
    error = w.last_error();
    return 1;
  }
  if (!w.close()) {
    error = w.last_error();
    return 1;
  }
  return 0;
}

bool ends_with(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  std::string end = s.substr(s.size() - tail.size());
  std::transform(end.begin(), end.end(), end.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return end == tail;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace taskrec;
  if (argc >= 2 && std::string(argv[1]) == "--help") {
    std::cout << kUsage;
    return 0;
  }
  std::string file;
  std::string intrinsics_text;
  std::string model_path, record_dir;
  bool model_given = false;
  long repeat = 1;
  objects::SegmenterConfig config;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool has_value = k + 1 < argc;
    double v = 0;
    if (a == "--intrinsics" && has_value) {
      intrinsics_text = argv[++k];
    } else if (a == "--repeat" && has_value) {
      unsigned long long n = 0;
      if (!tools::parse_count(argv[++k], 1, 100000, n))
        return bad(std::string("--repeat `").append(hal::excerpt(argv[k])).append("` is not a whole number in [1, 100000]"));
      repeat = static_cast<long>(n);
    } else if ((a == "--voxel" || a == "--plane-dist" || a == "--tolerance") && has_value) {
      if (!tools::parse_real(argv[++k], 1e-6, 10, v))
        return bad(std::string(a).append(" `").append(hal::excerpt(argv[k])).append("` is not a positive number of metres (at most 10)"));
      (a == "--voxel" ? config.voxel_m : a == "--plane-dist" ? config.plane_distance_m : config.tolerance_m) =
          static_cast<float>(v);
    } else if (a == "--min-points" && has_value) {
      unsigned long long n = 0;
      if (!tools::parse_count(argv[++k], 1, 10000000, n))
        return bad(std::string("--min-points `").append(hal::excerpt(argv[k])).append("` is not a whole number in [1, 10000000]"));
      config.min_cluster_points = static_cast<std::uint32_t>(n);
    } else if (a == "--model" && has_value) {
      model_path = argv[++k];
      model_given = true;
    } else if (a == "--record" && has_value) {
      record_dir = argv[++k];
    } else if (!a.empty() && a[0] != '-' && file.empty()) {
      file = a;
    } else {
      return bad(std::string("unknown option or missing value `").append(hal::excerpt(a)).append("`"));
    }
  }
  if (file.empty()) return bad("no FILE");
  if (objects::Segmenter::validate(config) != Status::kOk)
    return bad("the settings are out of range: --voxel in [0.002, 0.2], --plane-dist in (0, 0.2], "
               "--tolerance at most 4 voxels");

  tools::PointCloud cloud;
  std::string error;
  if (ends_with(file, ".pcd")) {
    if (!tools::read_pcd(file, cloud, error)) return bad(error);
  } else {
    if (intrinsics_text.empty())
      return bad(std::string(file).append(": a depth image needs --intrinsics fx,fy,cx,cy"));
    objects::Intrinsics k;
    if (!tools::parse_intrinsics(intrinsics_text, k, error)) return bad(error);
    if (!tools::read_depth_image(file, k, cloud, error)) return bad(error);
  }

  if (!record_dir.empty()) {
    // The frame as a one-frame recording, for labelling it (objects.txt) and training from it.
    if (!cloud.has_rgb || cloud.width != hal::kWidth || cloud.height != hal::kHeight || cloud.size() != hal::kPixels)
      return bad(file + ": --record needs an organised 640x480 cloud with colour");
    const int rc = record_frame(cloud, record_dir, error);
    if (rc != 0) {
      std::cerr << "taskrec-perceive: " << error << "\n";
      return rc;
    }
  }
  // The recogniser's model: --model FILE (an error when it does not load), else the default file when it
  // exists; --model none: segmentation only.
  std::unique_ptr<objects::ObjectRecognizer> recognizer;
  if (!model_given) {
    const std::string fallback = std::string(TASKREC_SOURCE_DIR) + "/config/objects_svm.yaml";
    if (std::filesystem::exists(fallback)) model_path = fallback;
  }
  if (!model_path.empty() && model_path != "none") {
    objects::ObjectModel model;
    if (!io::load_objects_model(model_path, model, error)) return bad(error);
    recognizer = std::make_unique<objects::ObjectRecognizer>();
    if (recognizer->configure(model) != Status::kOk) return bad(model_path + ": the model does not configure");
  }
  constexpr std::size_t kMaxReported = capacity::kMaxClusters;
  std::vector<objects::ClassProbability> best(kMaxReported);
  std::vector<float> distance(kMaxReported, 0.0f);
  std::vector<char> known(kMaxReported, 1);
  std::vector<float> descriptor(objects::kDescriptorLength);
  const std::uint8_t* rgb = cloud.has_rgb ? cloud.rgb.data() : nullptr;

  objects::Segmenter segmenter(config);
  const bool organised = cloud.height > 1 && cloud.width > 1 && cloud.width * cloud.height == cloud.size();
  using clock = std::chrono::steady_clock;
  const auto us = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  std::vector<double> t_voxel, t_plane, t_cluster, t_total, t_gather, t_describe, t_classify, t_per_cluster;
  t_gather.reserve(static_cast<std::size_t>(repeat));
  t_describe.reserve(static_cast<std::size_t>(repeat));
  t_classify.reserve(static_cast<std::size_t>(repeat));
  t_per_cluster.reserve(static_cast<std::size_t>(repeat));
  t_voxel.reserve(static_cast<std::size_t>(repeat));
  t_plane.reserve(static_cast<std::size_t>(repeat));
  t_cluster.reserve(static_cast<std::size_t>(repeat));
  t_total.reserve(static_cast<std::size_t>(repeat));
  Status status = Status::kOk;
  const std::size_t allocations_before = allocation_count();
  for (long r = 0; r < repeat; ++r) {
    // An organised frame (a Kinect's) in image space: the plane from a pixel sample, then only the points
    // above it voxelized; an unorganised cloud voxelized whole, then the plane.
    const auto t0 = clock::now();
    const Status sv = organised ? segmenter.organized_plane(cloud.xyz.data(), cloud.width, cloud.height)
                                : segmenter.voxelize(cloud.xyz.data(), cloud.size());
    const auto t1 = clock::now();
    const Status sp = organised ? segmenter.voxelize_above(cloud.xyz.data(), cloud.width, cloud.height)
                                : segmenter.fit_plane();
    const auto t2 = clock::now();
    const Status sc = segmenter.cluster();
    const auto t3 = clock::now();
    if (recognizer) {
      // Describe and classify every cluster; the colours are gathered as part of describing.
      double describe_us = 0, classify_us = 0;
      const auto d0 = clock::now();
      if (organised) recognizer->gather_organized(cloud.xyz.data(), rgb, cloud.width, cloud.height, segmenter);
      else recognizer->gather(cloud.xyz.data(), rgb, cloud.size(), segmenter);
      describe_us += us(d0, clock::now());
      t_gather.push_back(describe_us);
      for (std::size_t c = 0; c < segmenter.cluster_count() && c < kMaxReported; ++c) {
        const auto a = clock::now();
        const Status sd = recognizer->describe(c, descriptor.data());
        const auto b = clock::now();
        if (sd == Status::kOk && recognizer->classify(descriptor.data(), &best[c], 1) == Status::kOk) {
          distance[c] = recognizer->nearest_support_distance();
          known[c] = recognizer->known();
        } else {
          best[c] = objects::ClassProbability{};
        }
        describe_us += us(a, b);
        classify_us += us(b, clock::now());
      }
      t_describe.push_back(describe_us);
      t_classify.push_back(classify_us);
      const double clusters = static_cast<double>(std::min(segmenter.cluster_count(), kMaxReported));
      t_per_cluster.push_back(clusters > 0 ? (describe_us + classify_us) / clusters : 0.0);
    }
    status = sv != Status::kOk ? sv : sp != Status::kOk ? sp : sc;
    t_voxel.push_back(us(organised ? t1 : t0, organised ? t2 : t1));
    t_plane.push_back(us(organised ? t0 : t1, organised ? t1 : t2));
    t_cluster.push_back(us(t2, t3));
    t_total.push_back(us(t0, clock::now()));
  }
  const std::size_t allocations = allocation_count() - allocations_before;
  if (status != Status::kOk) std::cerr << "taskrec-perceive: warning: " << to_string(status) << "\n";

  std::vector<char> buffer(1 << 16);
  events::JsonWriter w(buffer.data(), buffer.size());
  const objects::SegmentationCounts& n = segmenter.counts();
  const objects::Plane& plane = segmenter.plane();
  w.begin_object();
  w.key("organised");
  w.boolean(organised);
  w.key("input_points");
  w.integer(n.input_points);
  w.key("downsampled_points");
  w.integer(n.downsampled_points);
  w.key("plane");
  if (plane.found) {
    w.begin_array();
    for (float c : {plane.a, plane.b, plane.c, plane.d}) w.number(c);
    w.end_array();
  } else {
    w.null();
  }
  w.key("plane_inliers");
  w.integer(plane.inliers);
  w.key("object_voxels");
  w.integer(n.object_voxels);
  w.key("clusters");
  w.begin_array();
  for (std::size_t k = 0; k < segmenter.cluster_count(); ++k) {
    const objects::Cluster& c = segmenter.cluster_at(k);
    w.begin_object();
    w.key("points");
    w.integer(c.points);
    w.key("centroid");
    w.begin_array();
    for (int a = 0; a < 3; ++a) w.number(c.centroid[a]);
    w.end_array();
    w.key("label");
    if (recognizer && best[k].label >= 0 && !known[k]) {
      // Farther from every support vector than the model's unknown_distance: none of its classes.
      w.string("unknown");
      w.key("p");
      w.null();
      w.key("distance");
      w.number(distance[k]);
    } else if (recognizer && best[k].label >= 0) {
      w.string(recognizer->name(best[k].label));
      w.key("p");
      w.number(best[k].p);
      w.key("distance");
      w.number(distance[k]);
    } else {
      w.null();
      w.key("p");
      w.null();
      w.key("distance");
      w.null();
    }
    w.end_object();
  }
  w.end_array();
  w.key("timing_us");
  w.begin_object();
  w.key("voxel");
  w.number(median(t_voxel));
  w.key("plane");
  w.number(median(t_plane));
  w.key("cluster");
  w.number(median(t_cluster));
  w.key("gather");
  if (recognizer) w.number(median(t_gather));
  else w.null();
  w.key("describe");
  if (recognizer) w.number(median(t_describe));
  else w.null();
  w.key("classify");
  if (recognizer) w.number(median(t_classify));
  else w.null();
  w.key("describe_classify_per_cluster");
  if (recognizer && segmenter.cluster_count() > 0) w.number(median(t_per_cluster));
  else w.null();
  w.key("total");
  w.number(median(t_total));
  w.end_object();
  w.key("gathered_points");
  if (recognizer) w.integer(recognizer->gathered_points());
  else w.null();
  w.key("repeats");
  w.integer(repeat);
  w.key("allocations");
  w.integer(static_cast<long long>(allocations));
  w.key("dropped");
  w.begin_object();
  w.key("points");
  w.integer(n.dropped_points);
  w.key("object_voxels");
  w.integer(n.dropped_object_voxels);
  w.key("small_clusters");
  w.integer(n.small_clusters);
  w.key("clusters");
  w.integer(n.dropped_clusters);
  w.end_object();
  w.end_object();
  if (w.overflowed()) {
    std::cerr << "taskrec-perceive: the JSON output overflowed its buffer\n";
    return 1;
  }
  std::cout << w.view() << "\n";
  return 0;
}

// taskrec-depth-skeleton: the depth-only skeleton (algo/body/depth_skeleton.hpp) on real depth images or on
// a simulated scenario.
//   taskrec-depth-skeleton FILE.png... [--intrinsics fx,fy,cx,cy] [--step N] [--json] [--out PICTURE.png]
//     16-bit depth PNGs in millimetres, each tracked alone; prints per frame the status, the torso, the hands
//     and the geodesic extrema; --out writes the frames side by side with what was found.
//   taskrec-depth-skeleton --scenario FILE [--config FILE] [--background N] [--smoothing A] [--json]
//     every frame of a simulated scenario against the simulator's ground truth (N empty-kitchen frames
//     learned first, default 5); prints the share of frames with both hands within 10 cm.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "algo/body/depth_skeleton.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"
#include "hal/common/excerpt.hpp"
#include "tools/body/sim_check.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/perception/point_cloud.hpp"

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

using namespace taskrec;

namespace {

const char* kUsage =
    "usage: taskrec-depth-skeleton FILE.png... [--intrinsics fx,fy,cx,cy] [--step N] [--json] [--out PICTURE.png]\n"
    "       taskrec-depth-skeleton --scenario FILE [--config FILE] [--background N] [--smoothing A] [--step N] "
    "[--json] [--out PICTURE.png --frame N...]\n";

bool parse_intrinsics(const std::string& text, body::DepthSkeletonConfig& c) {
  float v[4];
  objects::Intrinsics in;
  std::string error;
  if (!tools::parse_intrinsics(text, in, error)) return false;
  v[0] = in.fx, v[1] = in.fy, v[2] = in.cx, v[3] = in.cy;
  c.fx = v[0], c.fy = v[1], c.cx = v[2], c.cy = v[3];
  return true;
}

// One frame's picture: depth in grey (near = bright), the person's nodes tinted, the extrema circled
// (yellow the head, white the hand candidates, grey the rest), the joints: torso green, right hand and
// elbow red, left hand and elbow blue.
cv::Mat draw(const cv::Mat& depth, const body::DepthSkeleton& t, const body::Skeleton& s, const std::string& title) {
  cv::Mat img(depth.rows, depth.cols, CV_8UC3);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const std::uint16_t d = depth.at<std::uint16_t>(v, u);
      const int g = d == 0 ? 0 : std::max(30, 255 - static_cast<int>((d - 500) * 200 / 2500));
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<std::uint8_t>(std::min(g, 255)), static_cast<std::uint8_t>(std::min(g, 255)),
                                          static_cast<std::uint8_t>(std::min(g, 255)));
    }
  }
  const int step = static_cast<int>(t.config().step);
  for (std::size_t i = 0; i < t.grid_height(); ++i) {
    for (std::size_t j = 0; j < t.grid_width(); ++j) {
      if (!t.person_node(i * t.grid_width() + j)) continue;
      const cv::Rect r(static_cast<int>(j) * step, static_cast<int>(i) * step, step, step);
      cv::Mat roi = img(r);
      roi = roi * 0.6 + cv::Scalar(90, 60, 0) * 0.4;
    }
  }
  for (std::size_t k = 0; k < t.extremum_count(); ++k) {
    const auto& x = t.extremum(k);
    const cv::Scalar c = x.role == body::Extremum::kHead ? cv::Scalar(0, 230, 255)
                         : x.role == body::Extremum::kHandCandidate ? cv::Scalar(255, 255, 255)
                                                                     : cv::Scalar(140, 140, 140);
    cv::circle(img, cv::Point(static_cast<int>(x.u), static_cast<int>(x.v)), 9, c, 2, cv::LINE_AA);
  }
  if (s.tracked) {
    const auto pt = [&](std::size_t j) {
      float u, v;
      t.project(s.joints[j].x, s.joints[j].y, s.joints[j].z, u, v);
      return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
    };
    const cv::Scalar red(40, 40, 230), blue(230, 120, 30), green(60, 200, 60);
    for (int side = 0; side < 2; ++side) {
      const std::size_t h = side == 0 ? body::kRightHand : body::kLeftHand;
      const std::size_t e = side == 0 ? body::kRightElbow : body::kLeftElbow;
      const cv::Scalar c = side == 0 ? red : blue;
      if (s.joints[h].confidence <= 0) continue;
      cv::line(img, pt(body::kTorso), pt(e), c, 2, cv::LINE_AA);
      cv::line(img, pt(e), pt(h), c, 2, cv::LINE_AA);
      cv::circle(img, pt(e), 5, c, cv::FILLED, cv::LINE_AA);
      cv::circle(img, pt(h), 8, c, cv::FILLED, cv::LINE_AA);
    }
    cv::circle(img, pt(body::kTorso), 9, green, cv::FILLED, cv::LINE_AA);
  }
  cv::putText(img, title, cv::Point(8, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 230, 255), 1, cv::LINE_AA);
  return img;
}

// The pictures at half size, four to a row.
bool write_sheet(const std::vector<cv::Mat>& pictures, const std::string& out) {
  const int cols = std::min<int>(4, static_cast<int>(pictures.size()));
  const int rows = (static_cast<int>(pictures.size()) + cols - 1) / cols;
  cv::Mat sheet(rows * 240, cols * 320, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t k = 0; k < pictures.size(); ++k) {
    cv::Mat small;
    cv::resize(pictures[k], small, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
    small.copyTo(sheet(cv::Rect(static_cast<int>(k % static_cast<std::size_t>(cols)) * 320,
                                static_cast<int>(k / static_cast<std::size_t>(cols)) * 240, 320, 240)));
  }
  bool written = false;
  try {
    written = cv::imwrite(out, sheet);
  } catch (const cv::Exception& e) {
    std::cerr << "taskrec-depth-skeleton: cannot write " << out << ": " << hal::excerpt(e.what(), 200) << "\n";
    return false;
  }
  if (!written) std::cerr << "taskrec-depth-skeleton: cannot write " << out << "\n";
  return written;
}

void print_joint(const char* name, const body::JointEstimate& j, bool comma) {
  std::printf("\"%s\":[%.3f,%.3f,%.3f,%.1f]%s", name, j.x, j.y, j.z, j.confidence, comma ? "," : "");
}

int run_files(const std::vector<std::string>& files, const body::DepthSkeletonConfig& c, bool json,
              const std::string& out) {
  body::DepthSkeleton t;
  if (t.configure(c, 640, 480) != body::BodyStatus::kOk) {
    std::cerr << "taskrec-depth-skeleton: a setting is out of its range\n";
    return 2;
  }
  std::vector<cv::Mat> pictures;
  int failures = 0;
  for (const std::string& path : files) {
    // The project's depth reader: a regular file, its header's size checked before OpenCV decodes it.
    cv::Mat d;
    std::string error;
    if (!tools::read_depth_mm(path, d, error)) {
      std::cerr << "taskrec-depth-skeleton: " << error << "\n";
      return tools::kExitBadInput;
    }
    t.reset();  // each file alone: no smoothing across unrelated frames
    body::Skeleton s;
    const body::BodyStatus st = t.track(d.ptr<std::uint16_t>(), 640, 480, s);
    const auto& n = t.counts();
    failures += st != body::BodyStatus::kOk || n.hand_candidates < 2;
    const std::string name = path.substr(path.find_last_of('/') + 1);
    if (json) {
      std::printf("{\"file\":\"%s\",\"status\":\"%s\",\"person_nodes\":%zu,\"person_area_m2\":%.3f,\"head\":%s,"
                  "\"hand_candidates\":%zu,\"extrema\":%zu,",
                  name.c_str(), to_string(st), n.person_nodes, n.person_area_m2, n.head ? "true" : "false",
                  n.hand_candidates, n.extrema);
      print_joint("torso", s.joints[body::kTorso], true);
      print_joint("right_hand", s.joints[body::kRightHand], true);
      print_joint("left_hand", s.joints[body::kLeftHand], true);
      print_joint("right_elbow", s.joints[body::kRightElbow], true);
      print_joint("left_elbow", s.joints[body::kLeftElbow], false);
      std::printf("}\n");
    } else {
      std::printf("%-34s %-9s person %5zu nodes %.2f m2, head %s, %zu hand candidates, torso (%.2f %.2f %.2f)\n",
                  name.c_str(), to_string(st), n.person_nodes, n.person_area_m2, n.head ? "yes" : "no",
                  n.hand_candidates, s.joints[body::kTorso].x, s.joints[body::kTorso].y, s.joints[body::kTorso].z);
    }
    if (!out.empty()) pictures.push_back(draw(d, t, s, name.substr(0, name.find('.'))));
  }
  if (!out.empty() && !pictures.empty() && !write_sheet(pictures, out)) return tools::kExitOutputFailed;
  return failures == 0 ? 0 : 1;
}

int run_scenario(const std::string& config_path, const std::string& scenario_path, std::size_t background,
                 float smoothing, std::size_t step, bool json, const std::string& out, const std::vector<long>& frames) {
  io::RuntimeConfig config;
  std::string error;
  if (!io::load_runtime_config(config_path, config, error)) {
    std::cerr << "taskrec-depth-skeleton: " << error << "\n";
    return 2;
  }
  hal::sim::Scenario scenario;
  if (!io::load_scenario(scenario_path, scenario, error)) {
    std::cerr << "taskrec-depth-skeleton: " << error << "\n";
    return 2;
  }
  body::DepthSkeletonConfig c = tools::skeleton_config(config);
  if (smoothing > 0) c.smoothing = smoothing;
  if (step > 0) c.step = step;
  tools::SimCheck r;
  std::vector<cv::Mat> pictures;
  const auto each = [&](std::uint64_t n, const std::uint16_t* depth, const body::DepthSkeleton& t,
                        const body::Skeleton& s, const hal::Skeleton& truth) {
    if (std::getenv("TASKREC_SKELETON_EXTREMA") && std::find(frames.begin(), frames.end(), static_cast<long>(n)) != frames.end()) {
      for (std::size_t k = 0; k < t.extremum_count(); ++k) {
        const auto& x = t.extremum(k);
        std::printf("frame %llu extremum %zu role %d geodesic %.3f root (%+.2f %+.2f) at (%.2f %.2f %.2f)\n",
                    static_cast<unsigned long long>(n), k, static_cast<int>(x.role), x.geodesic_m, x.root_dx, x.root_dy,
                    x.x, x.y, x.z);
      }
    }
    if (std::getenv("TASKREC_SKELETON_JOINTS")) {
      // Per frame: each hand's estimate and the simulator's, metres in the camera frame.
      const auto& e = s.joints;
      std::printf("frame %llu right (%.2f %.2f %.2f) true (%.2f %.2f %.2f) left (%.2f %.2f %.2f) true (%.2f %.2f %.2f)\n",
                  static_cast<unsigned long long>(n), e[0].x, e[0].y, e[0].z, truth.joints[0].x, truth.joints[0].y,
                  truth.joints[0].z, e[1].x, e[1].y, e[1].z, truth.joints[1].x, truth.joints[1].y, truth.joints[1].z);
    }
    if (out.empty() || std::find(frames.begin(), frames.end(), static_cast<long>(n)) == frames.end()) return;
    const cv::Mat d(480, 640, CV_16UC1, const_cast<std::uint16_t*>(depth));
    cv::Mat img = draw(d, t, s, scenario.name + " frame " + std::to_string(n));
    // The truth's hands as rings of the side's colour.
    for (std::size_t h = 0; h < 2; ++h) {
      float u, v;
      t.project(truth.joints[h].x, truth.joints[h].y, truth.joints[h].z, u, v);
      cv::circle(img, cv::Point(static_cast<int>(u), static_cast<int>(v)), 14,
                 h == 0 ? cv::Scalar(40, 40, 230) : cv::Scalar(230, 120, 30), 2, cv::LINE_AA);
    }
    pictures.push_back(img);
  };
  if (!tools::check_on_scenario(config, scenario, c, background, r, error, each)) {
    std::cerr << "taskrec-depth-skeleton: " << error << "\n";
    return 2;
  }
  if (!pictures.empty() && !write_sheet(pictures, out)) return tools::kExitOutputFailed;
  std::vector<float> us(r.track_us.begin(), r.track_us.end());
  const double f = static_cast<double>(r.frames ? r.frames : 1);
  if (json) {
    std::printf("{\"scenario\":\"%s\",\"frames\":%zu,\"tracked\":%zu,\"both_hands_10cm\":%.4f,\"right_hand_10cm\":%.4f,"
                "\"left_hand_10cm\":%.4f,\"both_hands_10cm_any_side\":%.4f,\"empty_handed_frames\":%zu,\"empty_handed_both_hands_10cm\":%.4f,\"hand_error_median_m\":%.4f,"
                "\"hand_error_p90_m\":%.4f,\"elbow_error_median_m\":%.4f,\"torso_error_median_m\":%.4f,"
                "\"track_median_us\":%.1f,\"track_p90_us\":%.1f,\"background_frames\":%zu,\"smoothing\":%.2f,\"step\":%zu}\n",
                scenario.name.c_str(), r.frames, r.tracked, r.share(), r.right_10cm / f, r.left_10cm / f,
                r.both_hands_10cm_any_side / f, r.empty_handed,
                r.empty_handed ? static_cast<double>(r.empty_handed_both_10cm) / static_cast<double>(r.empty_handed) : 0.0,
                tools::quantile(r.hand_error_m, 0.5),
                tools::quantile(r.hand_error_m, 0.9), tools::quantile(r.elbow_error_m, 0.5),
                tools::quantile(r.torso_error_m, 0.5), tools::quantile(us, 0.5), tools::quantile(us, 0.9), background,
                c.smoothing, c.step);
  } else {
    if (std::getenv("TASKREC_SKELETON_FRAMES")) {
      for (const auto& p : r.per_frame) {
        std::printf("hold %2d frame %4llu  rh %6.3f lh %6.3f re %6.3f le %6.3f torso %6.3f  (%+.3f %+.3f %+.3f)\n",
                    p.in_hand, static_cast<unsigned long long>(p.frame), p.error_m[0], p.error_m[1], p.error_m[2], p.error_m[3],
                    p.error_m[4], p.torso_delta_m[0], p.torso_delta_m[1], p.torso_delta_m[2]);
      }
    }
    std::printf("%s: %zu frames, %zu with a person; both hands within 10 cm in %.1f %% (right %.1f %%, left %.1f %%, "
                "either labelling %.1f %%); holding nothing: %.1f %% of %zu frames\nhand error median %.1f cm, 90th percentile %.1f cm; elbow median %.1f cm; "
                "torso median %.1f cm; track() %.0f us median, %.0f us 90th percentile\n",
                scenario.name.c_str(), r.frames, r.tracked, 100 * r.share(), 100 * r.right_10cm / f,
                100 * r.left_10cm / f, 100 * r.both_hands_10cm_any_side / f,
                r.empty_handed ? 100.0 * static_cast<double>(r.empty_handed_both_10cm) / static_cast<double>(r.empty_handed) : 0.0,
                r.empty_handed, 100 * tools::quantile(r.hand_error_m, 0.5),
                100 * tools::quantile(r.hand_error_m, 0.9), 100 * tools::quantile(r.elbow_error_m, 0.5),
                100 * tools::quantile(r.torso_error_m, 0.5), tools::quantile(us, 0.5), tools::quantile(us, 0.9));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  body::DepthSkeletonConfig c;
  // The Kinect's depth camera (hal::KinectModel::depth): the Skeltrack frames are unregistered depth.
  c.fx = 594.21f, c.fy = 591.04f, c.cx = 339.5f, c.cy = 242.7f;
  std::vector<std::string> files;
  std::string out, scenario, config = std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml";
  bool json = false;
  std::size_t background = 5, step = 0;
  float smoothing = 0;
  std::vector<long> frames;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      if (a == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--json") {
        json = true;
      } else if (a == "--out" && k + 1 < argc) {
        out = argv[++k];
      } else if (a == "--frame" && k + 1 < argc) {
        frames.push_back(static_cast<long>(tools::count_option(a, argv[++k], 0, 1000000, "a frame number in [0, 1000000]")));
      } else if (a == "--scenario" && k + 1 < argc) {
        scenario = argv[++k];
      } else if (a == "--config" && k + 1 < argc) {
        config = argv[++k];
      } else if (a == "--background" && k + 1 < argc) {
        background = tools::count_option(a, argv[++k], 0, 1000, "a number of empty-kitchen frames in [0, 1000]");
      } else if (a == "--smoothing" && k + 1 < argc) {
        smoothing = static_cast<float>(tools::real_option(a, argv[++k], 0.001, 1, "the new measurement's weight in (0, 1]"));
      } else if (a == "--step" && k + 1 < argc) {
        step = tools::count_option(a, argv[++k], 2, 16, "pixels per graph node in [2, 16]");
        c.step = step;
      } else if (a == "--intrinsics" && k + 1 < argc) {
        if (!parse_intrinsics(argv[++k], c)) {
          std::cerr << "taskrec-depth-skeleton: --intrinsics wants fx,fy,cx,cy with positive focal lengths\n";
          return tools::kExitBadInput;
        }
      } else if (!a.empty() && a[0] == '-') {
        std::cerr << "taskrec-depth-skeleton: unknown option or missing value `" << hal::excerpt(a) << "`\n" << kUsage;
        return tools::kExitBadInput;
      } else {
        files.push_back(a);
      }
    }
  } catch (const tools::UsageError& e) {
    std::cerr << "taskrec-depth-skeleton: " << e.what() << "\n";
    return tools::kExitBadInput;
  }
  // The output picture is checked before any work: an unknown extension or a directory is refused at once.
  std::string error;
  if (!out.empty() && !tools::check_image_output(out, error)) {
    std::cerr << "taskrec-depth-skeleton: --out " << error << "\n";
    return tools::kExitBadInput;
  }
  if (!scenario.empty()) return run_scenario(config, scenario, background, smoothing, step, json, out, frames);
  if (files.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  return run_files(files, c, json, out);
}

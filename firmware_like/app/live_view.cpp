#include "firmware_like/app/live_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace taskrec::app {

namespace {

constexpr int kW = static_cast<int>(hal::kWidth), kH = static_cast<int>(hal::kHeight);
constexpr int kStrip = 110;  // the task strip under the images, pixels
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kYellow(0, 220, 255), kGreen(80, 200, 80),
    kOrange(0, 140, 255), kGrey(90, 90, 90);

void label(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, cv::Scalar colour = kWhite) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  cv::rectangle(img, {at.x - 2, at.y - sz.height - 3}, {at.x + sz.width + 2, at.y + base}, kBlack, cv::FILLED);
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

bool project(const hal::Intrinsics& k, Vec3 p, cv::Point& out) {
  if (!(p.z > 0.05f) || !std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  out = {static_cast<int>(std::lround(k.fx * p.x / p.z + k.cx)), static_cast<int>(std::lround(k.fy * p.y / p.z + k.cy))};
  return true;
}

std::string object_name(const loop::Runtime& rt, long label) {
  if (label < 0 || !rt.model()) return "?";
  return rt.model()->object_names[static_cast<std::size_t>(label)];
}

}  // namespace

LiveView::LiveView() : canvas_(std::make_unique<cv::Mat>()) {}
LiveView::~LiveView() = default;

bool LiveView::open(bool window, const std::string& snapshot_dir, std::uint32_t every, std::string& error) {
  window_ = window;
  dir_ = snapshot_dir;
  every_ = every ? every : 1;
  if (window_ && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    error = "--view needs a display (DISPLAY is not set); use --snapshot DIR to write the view as PNG files";
    return false;
  }
  if (!dir_.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) {
      error = dir_ + ": cannot create the snapshot folder: " + ec.message();
      return false;
    }
  }
  canvas_->create(kH + kStrip, 2 * kW, CV_8UC3);
  return true;
}

void LiveView::draw(const loop::Runtime& rt, cv::Mat& out) const {
  char buf[160];
  out.create(kH + kStrip, 2 * kW, CV_8UC3);
  out.setTo(cv::Scalar(30, 30, 30));
  const hal::RgbdFrame& f = rt.frame();
  const hal::Intrinsics& k = rt.config().kinect.rgb;
  cv::Mat colour = out(cv::Rect(0, 0, kW, kH));
  cv::Mat depth_view = out(cv::Rect(kW, 0, kW, kH));
  if (f.has_rgb) {
    cv::cvtColor(cv::Mat(kH, kW, CV_8UC3, f.rgb), colour, cv::COLOR_RGB2BGR);
  } else {
    label(colour, "no colour image", {20, 40});
  }
  // Depth: 0.4 m (warm) to 4 m (cool), no reading black.
  cv::Mat d(kH, kW, CV_16UC1, f.depth_mm), scaled, mapped;
  d.convertTo(scaled, CV_8UC1, -255.0 / 3600.0, 255.0 + 255.0 * 400.0 / 3600.0);
  cv::applyColorMap(scaled, mapped, cv::COLORMAP_JET);
  mapped.setTo(kBlack, d == 0);
  mapped.copyTo(depth_view);

  // The clusters the objects stage found, with their labels.
  for (std::size_t c = 0; c < rt.scene_count(); ++c) {
    if (static_cast<long>(c) == rt.carried_scene()) continue;  // it is in the hand: drawn as the tracked object
    const scene::SceneObject& o = rt.scene_object(c);
    cv::Point a, b, centre;
    if (!project(k, o.centroid, centre)) continue;
    const Vec3 lo{o.min.x, o.min.y, o.centroid.z}, hi{o.max.x, o.max.y, o.centroid.z};
    if (project(k, lo, a) && project(k, hi, b)) cv::rectangle(colour, a, b, kGreen, 1);
    std::snprintf(buf, sizeof buf, "%s %.2f", object_name(rt, o.label).c_str(), static_cast<double>(o.p));
    label(colour, buf, {centre.x - 30, std::min(a.y, b.y) - 4}, 0.45, kGreen);
  }
  // The tracked object.
  const loop::TrackedObject& t = rt.tracked();
  cv::Point tp;
  if (t.active && project(k, t.position, tp)) {
    cv::circle(colour, tp, 14, kOrange, 2, cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "held: %s %.2f", object_name(rt, t.label).c_str(), static_cast<double>(t.p));
    label(colour, buf, {tp.x + 16, tp.y + 4}, 0.5, kOrange);
  }
  // The skeleton: torso-elbow-hand on each side.
  if (rt.skeleton_ok()) {
    const hal::Skeleton& s = rt.skeleton();
    cv::Point j[hal::kJoints];
    bool ok[hal::kJoints];
    for (std::size_t n = 0; n < hal::kJoints; ++n) {
      ok[n] = s.joints[n].confidence > 0 && project(k, s.joints[n].position(), j[n]);
    }
    const auto bone = [&](hal::Joint a, hal::Joint b) {
      const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
      if (ok[ia] && ok[ib]) {
        cv::line(colour, j[ia], j[ib], kYellow, 2, cv::LINE_AA);
        cv::line(depth_view, j[ia], j[ib], kWhite, 2, cv::LINE_AA);
      }
    };
    bone(hal::Joint::kTorso, hal::Joint::kRightElbow);
    bone(hal::Joint::kRightElbow, hal::Joint::kRightHand);
    bone(hal::Joint::kTorso, hal::Joint::kLeftElbow);
    bone(hal::Joint::kLeftElbow, hal::Joint::kLeftHand);
    for (std::size_t n = 0; n < hal::kJoints; ++n) {
      if (ok[n]) cv::circle(colour, j[n], 5, kYellow, cv::FILLED, cv::LINE_AA);
    }
  }
  std::snprintf(buf, sizeof buf, "frame %llu", static_cast<unsigned long long>(f.number));
  label(colour, buf, {8, 20});
  label(depth_view, "depth 0.4-4 m", {8, 20});

  // The task strip: a bar per task and the predicted next subtask.
  cv::Mat strip = out(cv::Rect(0, kH, 2 * kW, kStrip));
  const dbn::TaskRecognizer* r = rt.recognizer();
  if (!r || !rt.model()) {
    label(strip, "no task model", {10, 30});
    return;
  }
  const dbn::TaskModel& m = *rt.model();
  const auto& belief = r->filter().task_belief();
  const int bar_x = 180, bar_w = 420, row = 28;
  for (std::size_t n = 0; n < m.tasks(); ++n) {
    const int y = 16 + static_cast<int>(n) * row;
    if (y + row > kStrip) break;
    const double p = n < belief.size() ? belief[n] : 0.0;
    cv::putText(strip, m.task_names[n], {10, y + 17}, cv::FONT_HERSHEY_SIMPLEX, 0.55, kWhite, 1, cv::LINE_AA);
    cv::rectangle(strip, {bar_x, y + 2}, {bar_x + bar_w, y + row - 6}, kGrey, 1);
    cv::rectangle(strip, {bar_x, y + 2}, {bar_x + static_cast<int>(bar_w * std::clamp(p, 0.0, 1.0)), y + row - 6},
                  p >= r->options().recognized_threshold ? kGreen : kOrange, cv::FILLED);
    std::snprintf(buf, sizeof buf, "%.3f", p);
    cv::putText(strip, buf, {bar_x + bar_w + 8, y + 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kWhite, 1, cv::LINE_AA);
  }
  const auto& next = r->filter().predicted_subtasks();
  std::size_t best = 0;
  for (std::size_t s = 1; s < next.size(); ++s) {
    if (next[s] > next[best]) best = s;
  }
  const int x = 2 * kW / 2 + 80;
  const loop::DbnSummary& dbn = rt.dbn();
  std::snprintf(buf, sizeof buf, "slices %zu, recognised: %s", dbn.slices,
                dbn.recognized >= 0 ? m.task_names[static_cast<std::size_t>(dbn.recognized)].c_str() : "none yet");
  cv::putText(strip, buf, {x, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.55, kWhite, 1, cv::LINE_AA);
  if (!next.empty() && dbn.slices > 0) {
    std::snprintf(buf, sizeof buf, "next: %s (p %.2f)", m.subtask_name(best).c_str(), next[best]);
    cv::putText(strip, buf, {x, 64}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kYellow, 1, cv::LINE_AA);
  }
  if (rt.last_gesture()[0] != '\0') {
    std::snprintf(buf, sizeof buf, "last gesture: %s (ended at frame %llu)", rt.last_gesture(),
                  static_cast<unsigned long long>(rt.last_gesture_frame()));
    cv::putText(strip, buf, {x, 94}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kWhite, 1, cv::LINE_AA);
  }
}

bool LiveView::update(const loop::Runtime& rt, std::string& error) {
  if (!active() || !rt.frame_ok()) return true;
  const std::uint64_t n = seen_++;
  if (n % every_ != 0 && !window_) return true;
  draw(rt, *canvas_);
  char buf[64];
  if (window_) {
    cv::imshow("taskrec", *canvas_);
    cv::waitKey(1);
  }
  if (!dir_.empty() && n % every_ == 0) {
    std::snprintf(buf, sizeof buf, "view_%06llu.png", static_cast<unsigned long long>(rt.frame().number));
    last_path_ = (std::filesystem::path(dir_) / buf).string();
    if (!cv::imwrite(last_path_, *canvas_)) {
      error = last_path_ + ": cannot write the snapshot";
      return false;
    }
    ++written_;
  }
  return true;
}

}  // namespace taskrec::app

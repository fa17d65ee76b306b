#include "tools/common/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace taskrec::tools {

namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, int thick = 1,
          cv::Scalar color = kBlack) {
  cv::putText(img, s, at, kFont, scale, color, thick, cv::LINE_AA);
}
cv::Size text_size(const std::string& s, double scale = 0.5, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}
void centred(cv::Mat& img, const std::string& s, cv::Point centre, double scale = 0.5, int thick = 1) {
  const cv::Size sz = text_size(s, scale, thick);
  text(img, s, {centre.x - sz.width / 2, centre.y + sz.height / 2}, scale, thick);
}
// Text rotated by 90 degrees (reading upwards), its centre at `centre`.
void vertical(cv::Mat& img, const std::string& s, cv::Point centre, double scale = 0.5) {
  const cv::Size sz = text_size(s, scale);
  cv::Mat tile(sz.height + 8, sz.width + 4, CV_8UC3, kWhite);
  text(tile, s, {2, sz.height + 2}, scale);
  cv::Mat rotated;
  cv::rotate(tile, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect r(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols, rotated.rows);
  const cv::Rect clipped = r & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() > 0) rotated(cv::Rect(clipped.x - r.x, clipped.y - r.y, clipped.width, clipped.height)).copyTo(img(clipped));
}
std::string fmt(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : std::min(3, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

struct Frame {
  cv::Rect area;
  double x_min, x_max, y_min, y_max;
  cv::Point map(double x, double y) const {
    const double fx = (x - x_min) / (x_max - x_min), fy = (y - y_min) / (y_max - y_min);
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
};

void axes(cv::Mat& img, const Frame& f, double x_tick, double y_tick, const std::string& x_label,
          const std::string& y_label, bool x_ticks) {
  for (double y = f.y_min; y <= f.y_max + 1e-9; y += y_tick) {
    const cv::Point a = f.map(f.x_min, y), b = f.map(f.x_max, y);
    cv::line(img, a, b, kGrid, 1);
    const std::string s = fmt(y, y_tick);
    const cv::Size sz = text_size(s, 0.45);
    text(img, s, {a.x - sz.width - 8, a.y + sz.height / 2}, 0.45);
  }
  if (x_ticks) {
    for (double x = f.x_min; x <= f.x_max + 1e-9; x += x_tick) {
      const cv::Point a = f.map(x, f.y_min);
      cv::line(img, a, {a.x, a.y + 5}, kBlack, 1);
      centred(img, fmt(x, x_tick), {a.x, a.y + 16}, 0.45);
    }
  }
  cv::rectangle(img, f.area, kBlack, 1);
  centred(img, x_label, {f.area.x + f.area.width / 2, f.area.y + f.area.height + 40}, 0.55);
  vertical(img, y_label, {f.area.x - 58, f.area.y + f.area.height / 2}, 0.55);
}

void legend(cv::Mat& img, const std::vector<std::string>& names, cv::Point top_right, bool bars) {
  int width = 0;
  for (const auto& n : names) width = std::max(width, text_size(n, 0.48).width);
  const int row = 22;
  const cv::Rect box(top_right.x - width - 50, top_right.y, width + 42, row * static_cast<int>(names.size()) + 8);
  cv::rectangle(img, box, kWhite, cv::FILLED);
  cv::rectangle(img, box, kBlack, 1);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const int y = box.y + 4 + row * static_cast<int>(k) + row / 2;
    if (bars) {
      cv::rectangle(img, {box.x + 8, y - 6}, {box.x + 26, y + 6}, palette(k), cv::FILLED);
    } else {
      cv::line(img, {box.x + 6, y}, {box.x + 28, y}, palette(k), 3, cv::LINE_AA);
    }
    text(img, names[k], {box.x + 34, y + 5}, 0.48);
  }
}

}  // namespace

cv::Scalar palette(std::size_t k) {
  // Okabe-Ito, BGR.
  static const cv::Scalar colours[] = {{178, 114, 0}, {0, 159, 230}, {115, 158, 0}, {0, 94, 213},
                                       {167, 121, 204}, {233, 180, 86}, {66, 228, 240}, {0, 0, 0}};
  return colours[k % 8];
}

cv::Mat draw(const LineChart& c, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, kWhite);
  centred(img, c.title, {width / 2, 22}, 0.65, 2);
  const Frame f{cv::Rect(90, 50, width - 120, height - 120), c.x_min, c.x_max, c.y_min, c.y_max};
  axes(img, f, c.x_tick, c.y_tick, c.x_label, c.y_label, true);
  for (double h : c.hlines) {
    const cv::Point a = f.map(c.x_min, h), b = f.map(c.x_max, h);
    for (int x = a.x; x < b.x; x += 12) cv::line(img, {x, a.y}, {std::min(x + 6, b.x), a.y}, {90, 90, 90}, 1);
    text(img, "threshold " + fmt(h, 0.01), {a.x + 6, a.y - 6}, 0.42, 1, {90, 90, 90});
  }
  // Earlier series are drawn wider, so that a series lying on top of another leaves its colour visible
  // around it (the paper's tea and coffee coincide for seven slices).
  std::vector<std::string> names;
  const int n = static_cast<int>(c.series.size());
  for (int k = 0; k < n; ++k) {
    const PlotSeries& s = c.series[static_cast<std::size_t>(k)];
    names.push_back(s.name);
    const int width = 2 + 3 * (n - 1 - k);
    for (std::size_t p = 0; p + 1 < s.x.size(); ++p) {
      cv::line(img, f.map(s.x[p], s.y[p]), f.map(s.x[p + 1], s.y[p + 1]), palette(k), width, cv::LINE_AA);
    }
    if (s.markers) {
      for (std::size_t p = 0; p < s.x.size(); ++p) {
        cv::circle(img, f.map(s.x[p], s.y[p]), 3 + width / 2, palette(k), cv::FILLED, cv::LINE_AA);
      }
    }
  }
  legend(img, names, {f.area.x + f.area.width - 8, f.area.y + 8}, false);
  return img;
}

cv::Mat draw(const BarChart& c, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, kWhite);
  centred(img, c.title, {width / 2, 22}, 0.65, 2);
  const int bottom_room = 130;
  const Frame f{cv::Rect(90, 50, width - 120, height - 50 - bottom_room), 0.0,
                static_cast<double>(std::max<std::size_t>(1, c.categories.size())), 0.0, c.y_max};
  axes(img, f, 1, c.y_tick, "", c.y_label, false);
  const std::size_t groups = c.values.size();
  const double slot = 1.0, bar = 0.8 / static_cast<double>(std::max<std::size_t>(1, groups));
  for (std::size_t cat = 0; cat < c.categories.size(); ++cat) {
    for (std::size_t g = 0; g < groups; ++g) {
      const double x0 = static_cast<double>(cat) * slot + 0.1 + static_cast<double>(g) * bar;
      const double v = std::clamp(c.values[g][cat], 0.0, c.y_max);
      cv::rectangle(img, f.map(x0, 0), f.map(x0 + bar * 0.92, v), palette(g), cv::FILLED);
      if (v >= 0.005 * c.y_max) {
        const std::string s = fmt(v, 0.01);
        const cv::Point top = f.map(x0 + bar * 0.46, v);
        const cv::Size sz = text_size(s, 0.36);
        text(img, s, {top.x - sz.width / 2, top.y - 4}, 0.36);
      }
    }
    // Category label, rotated, below the axis.
    const cv::Point centre = f.map(static_cast<double>(cat) + 0.5, 0);
    const cv::Size sz = text_size(c.categories[cat], 0.48);
    vertical(img, c.categories[cat], {centre.x, centre.y + 10 + sz.width / 2}, 0.48);
  }
  legend(img, c.group_names, {f.area.x + f.area.width - 8, f.area.y + 8}, true);
  return img;
}

cv::Mat draw(const Heatmap& c, int cw, int ch) {
  int label_w = 0;
  for (const auto& r : c.rows) label_w = std::max(label_w, text_size(r, 0.48).width);
  const int left = label_w + 20, top = 60;
  const int width = left + cw * static_cast<int>(c.columns.size()) + 20;
  const int height = top + ch * static_cast<int>(c.rows.size()) + 60;
  cv::Mat img(height, std::max(width, 480), CV_8UC3, kWhite);
  centred(img, c.title, {img.cols / 2, 20}, 0.6, 2);
  for (std::size_t col = 0; col < c.columns.size(); ++col) {
    centred(img, c.columns[col], {left + cw * static_cast<int>(col) + cw / 2, top - 12}, 0.45);
  }
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const int y = top + ch * static_cast<int>(r);
    const cv::Size sz = text_size(c.rows[r], 0.48);
    text(img, c.rows[r], {left - 10 - sz.width, y + ch / 2 + sz.height / 2}, 0.48);
    for (std::size_t col = 0; col < c.columns.size(); ++col) {
      const double v = std::clamp(c.values[r][col], 0.0, 1.0);
      const cv::Rect cell(left + cw * static_cast<int>(col), y, cw, ch);
      // White to blue with the probability.
      const cv::Scalar shade(255, 255 - 160 * v, 255 - 215 * v);
      cv::rectangle(img, cell, shade, cv::FILLED);
      cv::rectangle(img, cell, kGrid, 1);
      if (v >= c.hide_below && v > 0.0) {
        const std::string s = fmt(v, 0.01);
        const cv::Size vs = text_size(s, 0.42);
        text(img, s, {cell.x + (cw - vs.width) / 2, cell.y + (ch + vs.height) / 2}, 0.42, 1, v > 0.6 ? kWhite : kBlack);
      }
    }
  }
  centred(img, c.x_label, {left + cw * static_cast<int>(c.columns.size()) / 2, height - 25}, 0.5);
  return img;
}

}  // namespace taskrec::tools

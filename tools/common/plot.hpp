#pragma once
// Charts drawn with OpenCV for the tools' reports: axes with ticks and labels, a title and a legend.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace taskrec::tools {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  bool markers = true;
};

struct LineChart {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  double x_tick = 1, y_tick = 0.1;
  std::vector<PlotSeries> series;
  std::vector<double> hlines;  // dashed horizontal reference lines (a threshold)
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> categories;   // x axis, one group of bars each
  std::vector<std::string> group_names;  // legend, one bar per group in each category
  std::vector<std::vector<double>> values;  // values[group][category]
  double y_max = 1.0, y_tick = 0.1;
};

// Rows x columns of values in [0, 1], each cell shaded and printed (values below `hide_below` blank).
struct Heatmap {
  std::string title, x_label;
  std::vector<std::string> rows, columns;
  std::vector<std::vector<double>> values;  // values[row][column]
  double hide_below = 0.0;
};

cv::Mat draw(const LineChart& chart, int width = 960, int height = 560);
cv::Mat draw(const BarChart& chart, int width = 960, int height = 560);
cv::Mat draw(const Heatmap& chart, int cell_width = 70, int cell_height = 26);

// The colour of series k (a fixed, colour-blind-friendly palette), BGR.
cv::Scalar palette(std::size_t k);

// Writes a PNG; false with `error` naming the file when it cannot.
bool write_png(const std::string& path, const cv::Mat& image, std::string& error);

}  // namespace taskrec::tools

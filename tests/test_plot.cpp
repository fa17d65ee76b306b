// taskrec-plot's reader and writer: the PNGs of a hand-written run, and bad input named by file and line.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "tests/temp_path.hpp"
#include "tools/common/plot.hpp"
#include "tools/plot/events_plot.hpp"

using taskrec::tools::plot_events;
using taskrec::tools::PlotInputError;

namespace {

const char* kStep1 = R"({"type":"step","seq":0,"t":1,"observed":{"action":"take","object":"cup"},)"
                     R"("task":{"a":0.5,"b":0.5},"next":[{"subtask":"release cup","p":0.9}]})";
const char* kStep2 = R"({"type":"step","seq":1,"t":2,"observed":{"action":"release","object":"cup"},)"
                     R"("task":{"a":0.9,"b":0.1},"next":[{"subtask":"take boiler","p":0.6},{"subtask":"nothing","p":0.4}]})";
const char* kStats = R"({"type":"stats","seq":2,"stages":{"grab":{"enabled":true,"p50_us":3000,"p99_us":5000,)"
                     R"("budget_us":8000},"record":{"enabled":false,"p50_us":0,"p99_us":0,"budget_us":1}},)"
                     R"("cycle_us":{"p50":3100,"p99":5100}})";

std::string write_file(const std::string& name, const std::string& text) {
  const auto p = taskrec::testing::temp_path(name).string();
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::string& path) {
  try {
    plot_events(path, taskrec::testing::temp_path("plot_bad_out").string());
  } catch (const PlotInputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("taskrec-plot: a run's three plots, frame events counted as not plotted") {
  const auto events = write_file("plot_ok.jsonl", std::string(kStep1) + "\n" + R"({"type":"frame","seq":9})" + "\n" +
                                                      kStep2 + "\n" + kStats + "\n");
  const auto out = taskrec::testing::temp_path("plot_ok_out").string();
  const auto r = plot_events(events, out);
  CHECK(r.lines == 4);
  CHECK(r.steps == 2);
  CHECK(r.stats);
  REQUIRE(r.other_types.size() == 1);
  CHECK(r.other_types[0].first == "frame");
  REQUIRE(r.written.size() == 3);
  for (const auto& p : r.written) {
    const cv::Mat img = cv::imread(p);
    CHECK_FALSE(img.empty());
  }
  // The task chart draws both series in the palette's colours: each appears in the picture.
  const cv::Mat chart = cv::imread(r.written[0]);
  for (std::size_t k = 0; k < 2; ++k) {
    const cv::Scalar c = taskrec::tools::palette(k);
    const cv::Vec3b want(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
    int hits = 0;
    for (int y = 0; y < chart.rows; ++y)
      for (int x = 0; x < chart.cols; ++x) hits += chart.at<cv::Vec3b>(y, x) == want;
    CHECK(hits > 20);
  }
  std::filesystem::remove_all(out);
  std::filesystem::remove(events);
}

TEST_CASE("taskrec-plot: bad input names the file, the line and the field") {
  const auto broken = write_file("plot_broken.jsonl", std::string(kStep1) + "\n" + kStep2 + "\n{\"type\":\"step\",\n");
  CHECK(error_of(broken).find("plot_broken.jsonl:3: ") != std::string::npos);
  const auto no_task = write_file("plot_notask.jsonl", R"({"type":"step","t":1,"next":[]})" "\n");
  CHECK(error_of(no_task).find("plot_notask.jsonl:1: step event without a `task` object") != std::string::npos);
  const auto no_t = write_file("plot_not.jsonl", R"({"type":"step","task":{"a":1},"next":[]})" "\n");
  CHECK(error_of(no_t).find(":1: field `t` missing") != std::string::npos);
  const auto untyped = write_file("plot_untyped.jsonl", std::string(kStep1) + "\n[1,2]\n");
  CHECK(error_of(untyped).find("plot_untyped.jsonl:2: not an event") != std::string::npos);
  const auto nothing = write_file("plot_nothing.jsonl", R"({"type":"frame"})" "\n");
  CHECK(error_of(nothing).find("no step and no stats event") != std::string::npos);
  CHECK(error_of(taskrec::testing::temp_path("plot_missing.jsonl").string()).find("cannot open") != std::string::npos);
  for (const auto& p : {broken, no_task, no_t, untyped, nothing}) std::filesystem::remove(p);
}

// The PCD reader on small hand-made files in each encoding, and on truncated and malformed ones; LZF on
// hand-made streams; the depth-image reader's refusals; the intrinsics argument.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tests/temp_path.hpp"
#include "tools/perception/lzf.hpp"
#include "tools/perception/point_cloud.hpp"

using namespace taskrec;
using namespace taskrec::tools;

namespace {

// Per-process names (tests/temp_path.hpp): two ctest runs, or parallel cases, never share a file.
std::string temp_path(const std::string& name) {
  return taskrec::testing::temp_path(std::string("objects_").append(name)).string();
}

std::string write(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

template <typename T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

// LZF made of literal runs only (valid LZF: a control byte c < 32 then c + 1 bytes).
std::string lzf_literals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out.append(raw, i, n);
  }
  return out;
}

const float kX[4] = {0.1f, -0.2f, 0.3f, NAN};
const float kY[4] = {1.0f, 2.0f, -3.0f, NAN};
const float kZ[4] = {1.5f, 2.5f, 3.5f, NAN};
const std::uint32_t kRgb[4] = {0x00ff8040u, 0x00102030u, 0x00000000u, 0x00ffffffu};  // 0x00RRGGBB

std::string header(const std::string& data, const std::string& fields = "x y z rgb", const std::string& size = "4 4 4 4",
                   const std::string& type = "F F F U", const std::string& dims = "WIDTH 2\nHEIGHT 2\nPOINTS 4") {
  return std::string("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS ")
      .append(fields).append("\nSIZE ").append(size).append("\nTYPE ").append(type).append("\nCOUNT 1 1 1 1\n")
      .append(dims).append("\nVIEWPOINT 0 0 0 1 0 0 0\nDATA ").append(data).append("\n");
}

void check_cloud(const PointCloud& c) {
  REQUIRE(c.size() == 4);
  CHECK(c.width == 2);
  CHECK(c.height == 2);
  CHECK(c.organised());
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(c.xyz[3 * i] == doctest::Approx(kX[i]));
    CHECK(c.xyz[3 * i + 1] == doctest::Approx(kY[i]));
    CHECK(c.xyz[3 * i + 2] == doctest::Approx(kZ[i]));
  }
  CHECK(std::isnan(c.xyz[9]));
  REQUIRE(c.has_rgb);
  CHECK(c.rgb[0] == 0xff);
  CHECK(c.rgb[1] == 0x80);
  CHECK(c.rgb[2] == 0x40);
  CHECK(c.rgb[3] == 0x10);
  CHECK(c.rgb[5] == 0x30);
}

std::string binary_body() {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    put(s, kX[i]);
    put(s, kY[i]);
    put(s, kZ[i]);
    put(s, kRgb[i]);
  }
  return s;
}

std::string column_body() {
  std::string s;
  for (int i = 0; i < 4; ++i) put(s, kX[i]);
  for (int i = 0; i < 4; ++i) put(s, kY[i]);
  for (int i = 0; i < 4; ++i) put(s, kZ[i]);
  for (int i = 0; i < 4; ++i) put(s, kRgb[i]);
  return s;
}

std::string compressed_file(const std::string& body, std::uint32_t stated_unpacked) {
  const std::string packed = lzf_literals(body);
  std::string s = header("binary_compressed");
  put(s, static_cast<std::uint32_t>(packed.size()));
  put(s, stated_unpacked);
  return s + packed;
}

void check_refused(const std::string& name, const std::string& bytes, const std::string& words) {
  const std::string path = write(name, bytes);
  PointCloud c;
  std::string error;
  CHECK_FALSE(read_pcd(path, c, error));
  CHECK_MESSAGE(error.find(path) != std::string::npos, error);
  CHECK_MESSAGE(error.find(words) != std::string::npos, error);
}

}  // namespace

TEST_CASE("PCD ascii: organised, NaN holes, rgb packed as a float") {
  std::string s = header("ascii", "x y z rgb", "4 4 4 4", "F F F F");
  for (int i = 0; i < 4; ++i) {
    float packed;
    std::memcpy(&packed, &kRgb[i], 4);
    char line[160];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g\n", kX[i], kY[i], kZ[i], packed);
    s += line;
  }
  PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(read_pcd(write("ascii.pcd", s), c, error), error);
  check_cloud(c);
}

TEST_CASE("PCD binary: interleaved records") {
  PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(read_pcd(write("binary.pcd", header("binary") + binary_body()), c, error), error);
  check_cloud(c);
}

TEST_CASE("PCD binary_compressed: LZF of the fields stored as columns") {
  PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(read_pcd(write("compressed.pcd", compressed_file(column_body(), 64)), c, error), error);
  check_cloud(c);
}

TEST_CASE("PCD unorganised, xyz only, with an extra field skipped and a float64 x") {
  std::string s = header("binary", "x y z intensity", "8 4 4 4", "F F F U", "WIDTH 3\nHEIGHT 1\nPOINTS 3");
  for (int i = 0; i < 3; ++i) {
    put(s, static_cast<double>(kX[i]));
    put(s, kY[i]);
    put(s, kZ[i]);
    put(s, std::uint32_t{7});
  }
  PointCloud c;
  std::string error;
  REQUIRE_MESSAGE(read_pcd(write("unorganised.pcd", s), c, error), error);
  CHECK(c.size() == 3);
  CHECK_FALSE(c.organised());
  CHECK_FALSE(c.has_rgb);
  CHECK(c.xyz[3] == doctest::Approx(kX[1]));
  CHECK(c.xyz[8] == doctest::Approx(kZ[2]));
}

TEST_CASE("PCD truncated or malformed: refused with the file and what is wrong") {
  const std::string body = binary_body();
  check_refused("trunc_binary.pcd", header("binary") + body.substr(0, body.size() - 5), "binary data truncated");
  std::string cut = compressed_file(column_body(), 64);
  check_refused("trunc_compressed.pcd", cut.substr(0, cut.size() - 10), "binary_compressed data truncated");
  check_refused("wrong_unpacked.pcd", compressed_file(column_body(), 60), "uncompressed size");
  check_refused("no_sizes.pcd", header("binary_compressed") + "ab", "no size words");
  check_refused("trunc_ascii.pcd", header("ascii") + "0.1 1 1.5 7\n", "ascii data truncated");
  check_refused("bad_number.pcd", header("ascii") + "0.1 one 1.5 7\n", "field `y`");
  check_refused("few_values.pcd", header("ascii") + "0.1 1 1.5\n", "field `rgb` missing");
  check_refused("bad_type.pcd", header("binary", "x y z rgb", "4 4 4 4", "F F Q U"), "TYPE");
  check_refused("bad_size.pcd", header("binary", "x y z rgb", "4 4 3 4"), "SIZE");
  check_refused("few_sizes.pcd", header("binary", "x y z rgb", "4 4 4"), "SIZE has 3 entries");
  check_refused("no_xyz.pcd", header("binary", "x y w rgb"), "no x, y and z");
  check_refused("int_z.pcd", header("binary", "x y z rgb", "4 4 4 4", "F F U U"), "field `z` is not one float");
  check_refused("points.pcd", header("binary", "x y z rgb", "4 4 4 4", "F F F U", "WIDTH 2\nHEIGHT 2\nPOINTS 5"),
                "POINTS = 5");
  check_refused("data.pcd", header("zipped"), "DATA");
  check_refused("no_data.pcd", "VERSION 0.7\nFIELDS x y z\n", "no DATA line");
  check_refused("unknown.pcd", "VERSION 0.7\nFOO 1\n", "unknown header field `FOO`");
  PointCloud c;
  std::string error;
  CHECK_FALSE(read_pcd(temp_path("does_not_exist.pcd"), c, error));
  CHECK(error.find("cannot open file") != std::string::npos);
}

TEST_CASE("LZF: literal runs, short and long back-references, and malformed streams") {
  std::uint8_t out[16] = {};
  std::string error;
  // Literal "abc", a back-reference of length 6 + 2 = 8 at distance 2 + 1 = 3 (overlapping what it
  // writes), literal "X".
  const std::uint8_t refs[] = {2, 'a', 'b', 'c', (6 << 5) | 0, 2, 0, 'X'};
  REQUIRE_MESSAGE(taskrec::tools::lzf_decompress(refs, sizeof refs, out, 12, error), error);
  CHECK(std::string(reinterpret_cast<char*>(out), 12) == "abcabcabcabX");
  // The length field 7 means 7 + the next byte: 7 + 3 + 2 = 12 copies of the 'a' before it.
  const std::uint8_t long_ref[] = {0, 'a', (7 << 5) | 0, 3, 0};
  std::uint8_t run[13] = {};
  REQUIRE_MESSAGE(taskrec::tools::lzf_decompress(long_ref, sizeof long_ref, run, 13, error), error);
  CHECK(std::string(reinterpret_cast<char*>(run), 13) == std::string(13, 'a'));
  const std::uint8_t before_start[] = {0, 'a', (1 << 5) | 0, 5};
  CHECK_FALSE(taskrec::tools::lzf_decompress(before_start, sizeof before_start, out, 4, error));
  CHECK(error.find("before the start") != std::string::npos);
  const std::uint8_t literal_past_end[] = {5, 'a', 'b'};
  CHECK_FALSE(taskrec::tools::lzf_decompress(literal_past_end, sizeof literal_past_end, out, 6, error));
  CHECK(error.find("past the end") != std::string::npos);
  CHECK_FALSE(taskrec::tools::lzf_decompress(refs, sizeof refs, out, 14, error));  // short of the stated size
  CHECK(error.find("not the stated") != std::string::npos);
  CHECK_FALSE(taskrec::tools::lzf_decompress(refs, sizeof refs, out, 10, error));  // longer than stated
}

TEST_CASE("depth images: the wrong type or size is refused, a good one becomes an organised cloud") {
  const objects::Intrinsics k{525, 525, 319.5f, 239.5f};
  PointCloud c;
  std::string error;
  const std::string colour = temp_path("colour.png");
  cv::imwrite(colour, cv::Mat(480, 640, CV_8UC3, cv::Scalar(1, 2, 3)));
  CHECK_FALSE(read_depth_image(colour, k, c, error));
  CHECK(error.find("not 16-bit single-channel") != std::string::npos);
  CHECK(error.find(colour) != std::string::npos);
  const std::string small = temp_path("small.png");
  cv::imwrite(small, cv::Mat(240, 320, CV_16UC1, cv::Scalar(1000)));
  CHECK_FALSE(read_depth_image(small, k, c, error));
  CHECK(error.find("is 320x240") != std::string::npos);
  CHECK_FALSE(read_depth_image(temp_path("missing.png"), k, c, error));
  CHECK(error.find("cannot open file") != std::string::npos);
  const std::string good = temp_path("depth.png");
  cv::Mat d(480, 640, CV_16UC1, cv::Scalar(1200));
  d.at<std::uint16_t>(10, 20) = 0;
  cv::imwrite(good, d);
  REQUIRE_MESSAGE(read_depth_image(good, k, c, error), error);
  CHECK(c.width == 640);
  CHECK(c.height == 480);
  CHECK(std::isnan(c.xyz[3 * (10 * 640 + 20) + 2]));
  CHECK(c.xyz[3 * (240 * 640 + 320) + 2] == doctest::Approx(1.2));
  CHECK(c.xyz[3 * (240 * 640 + 320)] == doctest::Approx(0.5 * 1.2 / 525));
}

TEST_CASE("--intrinsics: four numbers, the focal lengths positive") {
  objects::Intrinsics k;
  std::string error;
  REQUIRE(parse_intrinsics("525,524,319.5,239.5", k, error));
  CHECK(k.fy == doctest::Approx(524));
  CHECK(k.cy == doctest::Approx(239.5));
  CHECK_FALSE(parse_intrinsics("525,525,319.5", k, error));
  CHECK(error.find("cy missing") != std::string::npos);
  CHECK_FALSE(parse_intrinsics("525,-1,319.5,239.5", k, error));
  CHECK(error.find("fy is `-1`") != std::string::npos);
  CHECK_FALSE(parse_intrinsics("525,525,x,239.5", k, error));
  CHECK(error.find("cx is `x`") != std::string::npos);
}

// The replay backend and fakenect's format: the real NYU frame, and every malformed input it must name.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "hal/common/raw_file.hpp"
#include "hal/replay/fakenect_format.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tests/hal/test_support.hpp"

using namespace taskrec;
using taskrec::testing::TempDir;

TEST_CASE("the NYU raw frame decodes as little-endian 11-bit disparity, and converts to the toolbox's metres") {
  const std::string path = testing::shared_data("nyu_fakenect_raw_frame/NYU_depth.pgm");
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: ", path, " is absent");
    return;
  }
  std::vector<std::uint8_t> file(700000);
  std::size_t size = 0;
  char error[512];
  REQUIRE(hal::read_file(path.c_str(), file.data(), file.size(), size, error, sizeof error) == hal::HalStatus::kOk);
  CHECK(size == 614417);
  std::vector<std::uint16_t> raw(hal::kPixels);
  REQUIRE_MESSAGE(hal::fakenect::decode_depth(file.data(), size, path.c_str(), raw.data(), error, sizeof error) ==
                      hal::HalStatus::kOk,
                  error);
  // The README's figures: values 839..2047, 22,199 invalid (2047), median valid 985. Big-endian decoding
  // would give values far above 2047.
  const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
  CHECK(*lo == 839);
  CHECK(*hi == 2047);
  CHECK(std::count(raw.begin(), raw.end(), hal::kInvalidDisparity) == 22199);
  std::vector<std::uint16_t> valid;
  for (auto v : raw) if (v != hal::kInvalidDisparity) valid.push_back(v);
  std::nth_element(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2), valid.end());
  CHECK(valid[valid.size() / 2] == 985);

  // Our conversion (config/runtime.yaml: libfreenect's glpclview fit) against the NYU toolbox's
  // 351.3 / (1092.5 - raw): the same 3.27 m at the frame's median; the two calibrations (of different
  // Kinects) part by up to 4.4 % at the frame's nearest value, which is why the constants are in the config.
  const auto config = testing::default_config();
  hal::DisparityTable table;
  table.build(config.kinect);
  CHECK(table.to_mm(985) == doctest::Approx(351.3 / (1092.5 - 985) * 1000.0).epsilon(0.001));
  for (std::uint16_t r = 839; r <= 1000; r += 10) {
    const double nyu_mm = 351.3 / (1092.5 - r) * 1000.0;
    CHECK_MESSAGE(std::fabs(table.to_mm(r) - nyu_mm) / nyu_mm < 0.045, "raw ", r);
  }
  CHECK(table.to_mm(hal::kInvalidDisparity) == 0);
  // mm -> raw -> mm stays within one disparity step.
  for (double mm = 600; mm < 4000; mm += 137) {
    const auto r = table.to_raw(mm);
    CHECK(std::fabs(table.to_mm(r) - mm) < mm * mm * 3.1e-6 + 1.0);
  }
}

TEST_CASE("the NYU frame through the replay backend: registered depth and its colour image") {
  TempDir dir("nyu");
  if (!testing::nyu_folder(dir)) {
    MESSAGE("skipped: the NYU frame is absent");
    return;
  }
  const auto config = testing::default_config();
  hal::ReplayRecording replay(dir.str(), config.kinect, nullptr);
  REQUIRE_MESSAGE(replay.open() == hal::HalStatus::kOk, replay.last_error());
  CHECK(replay.frames() == 1);
  CHECK_FALSE(replay.disparity_registered());  // a plain fakenect recording: a Kinect's, registered here
  hal::FrameBuffers b;
  b.allocate();
  auto f = b.view();
  REQUIRE_MESSAGE(replay.grab(f) == hal::HalStatus::kOk, replay.last_error());
  CHECK(f.has_rgb);
  CHECK(f.device_timestamp == 1000);
  CHECK(f.out_of_range == 0);
  const auto valid = std::count_if(b.depth_mm.begin(), b.depth_mm.end(), [](auto d) { return d != 0; });
  // 22,199 pixels have no reading; registration leaves more holes: colour pixels that no depth pixel lands
  // on (nearest-pixel forward mapping, no hole filling) and the band the 2.5 cm baseline shifts out of view.
  CHECK(valid > 200000);
  CHECK(valid < static_cast<long>(hal::kPixels) - 22199);
  // The colour image: the README's P6 frame, byte for byte after its 15-byte header.
  const std::string ppm = testing::read_text(testing::shared_data("nyu_fakenect_raw_frame/NYU_color.ppm"));
  REQUIRE(ppm.size() == 921615);
  CHECK(std::equal(b.rgb.begin(), b.rgb.end(), reinterpret_cast<const std::uint8_t*>(ppm.data()) + 15));
  CHECK(replay.grab(f) == hal::HalStatus::kEndOfStream);
}

TEST_CASE("fakenect file names and headers") {
  hal::fakenect::IndexEntry e;
  CHECK(hal::fakenect::parse_index_line("d-1294.123456-4000000000.pgm", 28, e));
  CHECK(e.type == 'd');
  CHECK(e.time_s == doctest::Approx(1294.123456));
  CHECK(e.timestamp == 4000000000u);
  CHECK_FALSE(hal::fakenect::parse_index_line("x-1.0-2.pgm", 11, e));
  CHECK_FALSE(hal::fakenect::parse_index_line("d-abc-2.pgm", 11, e));
  char name[64];
  hal::fakenect::format_file_name('r', 0.033333, 33333, name, sizeof name);
  CHECK(std::string(name) == "r-0.033333-33333.ppm");
}

namespace {

void write_file(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::string depth_file(std::size_t data_bytes, const std::string& header = "P5 640 480 65535\n") {
  return header + std::string(data_bytes, '\x01');
}

// A one-frame recording whose depth file is `depth`; returns the grab status and the message.
hal::HalStatus grab_one(const TempDir& dir, const std::string& depth, std::string& message) {
  write_file(dir / "INDEX.txt", "d-0.000000-1.pgm\n");
  if (!depth.empty()) write_file(dir / "d-0.000000-1.pgm", depth);
  const auto config = testing::default_config();
  hal::ReplayRecording replay(dir.str(), config.kinect, nullptr);
  REQUIRE(replay.open() == hal::HalStatus::kOk);
  hal::FrameBuffers b;
  b.allocate();
  auto f = b.view();
  const auto s = replay.grab(f);
  message = replay.last_error();
  return s;
}

}  // namespace

TEST_CASE("bad recordings: each gives a status and a message naming the file") {
  std::string m;
  SUBCASE("truncated depth file") {
    TempDir dir("bad");
    CHECK(grab_one(dir, depth_file(1000), m) == hal::HalStatus::kCorrupt);
    CHECK(m.find("d-0.000000-1.pgm") != std::string::npos);
    CHECK(m.find("truncated: 1000 bytes of depth data, expected 614400") != std::string::npos);
  }
  SUBCASE("wrong size in the header") {
    TempDir dir("bad");
    CHECK(grab_one(dir, depth_file(614400, "P5 320 240 65535\n"), m) == hal::HalStatus::kCorrupt);
    CHECK(m.find("320x240") != std::string::npos);
  }
  SUBCASE("not a PGM") {
    TempDir dir("bad");
    CHECK(grab_one(dir, "hello", m) == hal::HalStatus::kCorrupt);
    CHECK(m.find("not a P5 file") != std::string::npos);
  }
  SUBCASE("missing file") {
    TempDir dir("bad");
    CHECK(grab_one(dir, "", m) == hal::HalStatus::kMissingFile);
    CHECK(m.find("d-0.000000-1.pgm: cannot open file: No such file") != std::string::npos);
  }
  SUBCASE("out-of-range disparity is counted, not hidden") {
    TempDir dir("bad");
    std::string bytes = "P5 640 480 65535\n" + std::string(hal::kPixels * 2, '\0');
    for (std::size_t k = 0; k < 100; ++k) bytes[17 + 2 * k + 1] = '\x10';  // 4096: above 11 bits
    CHECK(grab_one(dir, bytes, m) == hal::HalStatus::kOk);
    // grab_one's frame is gone; decode again to read the count.
    std::vector<std::uint16_t> raw(hal::kPixels), mm(hal::kPixels);
    char error[256];
    REQUIRE(hal::fakenect::decode_depth(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), "x",
                                        raw.data(), error, sizeof error) == hal::HalStatus::kOk);
    hal::DisparityTable t;
    t.build(testing::default_config().kinect);
    CHECK(hal::convert_depth(t, raw.data(), mm.data()) == 100);
  }
}

TEST_CASE("bad recording folders are refused at open with the file and line") {
  const auto config = testing::default_config();
  SUBCASE("no INDEX.txt") {
    TempDir dir("bad");
    hal::ReplayRecording r(dir.str(), config.kinect, nullptr);
    CHECK(r.open() == hal::HalStatus::kMissingFile);
    CHECK(std::string(r.last_error()).find("INDEX.txt: cannot open") != std::string::npos);
  }
  SUBCASE("a malformed INDEX line") {
    TempDir dir("bad");
    write_file(dir / "INDEX.txt", "d-0.000000-1.pgm\nnonsense\n");
    hal::ReplayRecording r(dir.str(), config.kinect, nullptr);
    CHECK(r.open() == hal::HalStatus::kCorrupt);
    CHECK(std::string(r.last_error()).find("INDEX.txt:2: `nonsense` is not a fakenect file name") != std::string::npos);
  }
  SUBCASE("a malformed skeleton line") {
    TempDir dir("bad");
    write_file(dir / "INDEX.txt", "d-0.000000-1.pgm\n");
    write_file(dir / "skeleton.txt", "# header\n0 0 1 1 2 3\n");
    hal::ReplayRecording r(dir.str(), config.kinect, nullptr);
    CHECK(r.open() == hal::HalStatus::kCorrupt);
    CHECK(std::string(r.last_error()).find("skeleton.txt:2:") != std::string::npos);
  }
  SUBCASE("an unknown key in taskrec.txt") {
    TempDir dir("bad");
    write_file(dir / "INDEX.txt", "d-0.000000-1.pgm\n");
    write_file(dir / "taskrec.txt", "source sim\ncolour blue\n");
    hal::ReplayRecording r(dir.str(), config.kinect, nullptr);
    CHECK(r.open() == hal::HalStatus::kCorrupt);
    CHECK(std::string(r.last_error()).find("taskrec.txt:2: unknown key `colour`") != std::string::npos);
  }
}

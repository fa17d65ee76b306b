// The crash table of docs/reliability.md, each row as found by hand on the tools: one clear line and exit status 2
// (1 for an output that cannot be written). Every input is made here, a few bytes long.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "tests/reliability/reliability_support.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/perception/point_cloud.hpp"

using namespace taskrec::testing;
using taskrec::tools::JsonValue;
using taskrec::tools::parse_json;
namespace fs = std::filesystem;

namespace {

const std::string kSource = TASKREC_SOURCE_DIR;

// A PCD header with the given fields and counts, then `data`.
std::string pcd(const std::string& fields, const std::string& sizes, const std::string& types, const std::string& counts,
                const std::string& points, const std::string& encoding, const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\nWIDTH " +
         points + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + encoding + "\n" + data;
}

void put_be32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

// A PNG of one IHDR chunk (16-bit grey of the given size) and IEND, with correct CRCs and no pixel data.
std::string png_header(std::uint32_t width, std::uint32_t height) {
  std::string s("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr = "IHDR";
  put_be32(ihdr, width);
  put_be32(ihdr, height);
  ihdr += std::string("\x10\x00\x00\x00\x00", 5);  // bit depth 16, grey, deflate, no filter, no interlace
  put_be32(s, 13);
  s += ihdr;
  put_be32(s, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(ihdr.data()), 17)));
  put_be32(s, 0);
  s += "IEND";
  put_be32(s, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>("IEND"), 4)));
  return s;
}

std::string temp(const std::string& name) { return temp_path(name).string(); }

}  // namespace

TEST_CASE("taskrec-perceive: a binary PCD whose POINTS x record size overflows size_t is refused") {
  // 999999999999 points of 8 + 8 + 8 + 8 x 999999999999 bytes: the product wraps around 2^64.
  const std::string f = temp("overflow.pcd");
  write_bytes(f, pcd("x y z pad", "8 8 8 8", "F F F F", "1 1 1 999999999999", "999999999999", "binary", "abcd"));
  const ToolRun r = run_tool("taskrec-perceive", {f, "--model", "none"});
  CHECK(r.status == 2);
  CHECK(r.err.find(f + ": header: POINTS 999999999999 x") != std::string::npos);
  CHECK(r.err.find("overflows") != std::string::npos);
}

TEST_CASE("taskrec-perceive: binary_compressed whose size wraps to an uncompressed size of 0 is refused") {
  // 2^39 points of 2^25 bytes (x, y, z doubles and 4194301 doubles of padding): exactly 2^64, which wraps
  // to 0, the uncompressed size the data states.
  const std::string f = temp("wrap0.pcd");
  write_bytes(f, pcd("x y z pad", "8 8 8 8", "F F F F", "1 1 1 4194301", "549755813888", "binary_compressed",
                     std::string(8, '\0')));
  const ToolRun r = run_tool("taskrec-perceive", {f, "--model", "none"});
  CHECK(r.status == 2);
  CHECK(r.err.find("overflows") != std::string::npos);
  CHECK(lines(r.err) >= 1);
}

TEST_CASE("taskrec-perceive: a 100-byte PCD claiming POINTS 999999999999 is refused before allocating") {
  for (const std::string encoding : {"ascii", "binary", "binary_compressed"}) {
    CAPTURE(encoding);
    std::string text = pcd("x y z", "4 4 4", "F F F", "1 1 1", "999999999999", encoding, "");
    text += std::string(text.size() < 100 ? 100 - text.size() : 8, '1');
    const std::string f = temp("huge_" + encoding + ".pcd");
    write_bytes(f, text);
    const ToolRun r = run_tool("taskrec-perceive", {f, "--model", "none"});
    CHECK(r.status == 2);
    CHECK(r.err.rfind("taskrec-perceive: " + f + ": ", 0) == 0);
    CHECK((r.err.find("truncated") != std::string::npos || r.err.find("cannot hold") != std::string::npos));
  }
}

TEST_CASE("taskrec-perceive and taskrec-depth-skeleton: a 16-bit PNG whose header says 100000x100000 is refused") {
  const std::string f = temp("huge.png");
  write_bytes(f, png_header(100000, 100000));
  const ToolRun p = run_tool("taskrec-perceive", {f, "--intrinsics", "525,525,319.5,239.5", "--model", "none"});
  CHECK(p.status == 2);
  CHECK(p.err.find(f + ": depth image is 100000x100000 (its header)") != std::string::npos);
  const ToolRun d = run_tool("taskrec-depth-skeleton", {f});
  CHECK(d.status == 2);
  CHECK(d.err.find(f + ": depth image is 100000x100000 (its header)") != std::string::npos);
  // A TIFF says the same in its first directory: little-endian, one IFD of ImageWidth and ImageLength.
  std::string tiff("II*\0\x08\0\0\0", 8);
  tiff += std::string("\x02\x00", 2);
  tiff += std::string("\x00\x01\x04\x00\x01\x00\x00\x00\xa0\x86\x01\x00", 12);  // 256 LONG 100000
  tiff += std::string("\x01\x01\x04\x00\x01\x00\x00\x00\xa0\x86\x01\x00", 12);  // 257 LONG 100000
  tiff += std::string(4, '\0');
  const std::string t = temp("huge.tif");
  write_bytes(t, tiff);
  const ToolRun pt = run_tool("taskrec-perceive", {t, "--intrinsics", "525,525,319.5,239.5", "--model", "none"});
  CHECK(pt.status == 2);
  CHECK(pt.err.find("100000x100000") != std::string::npos);
}

TEST_CASE("taskrec-depth-skeleton and taskrec-sim-snapshot: --out with an unknown extension or a directory is refused") {
  const std::string dir = temp("out_dir");
  fs::create_directories(dir);
  const std::string scenario = kSource + "/config/scenarios/prepare_tea_1.yaml";
  for (const std::string& out : {temp("picture.unknownext"), dir, temp("no_extension")}) {
    CAPTURE(out);
    const ToolRun d = run_tool("taskrec-depth-skeleton", {"--scenario", scenario, "--frame", "3", "--out", out});
    CHECK(d.status == 2);
    CHECK(d.err.rfind("taskrec-depth-skeleton: --out ", 0) == 0);
    CHECK(lines(d.err) == 1);
    const ToolRun s = run_tool("taskrec-sim-snapshot", {"--frame", "3", "--out", out});
    CHECK(s.status == 2);
    CHECK(s.err.rfind("taskrec-sim-snapshot: --out ", 0) == 0);
    CHECK(lines(s.err) == 1);
  }
  CHECK(run_tool("taskrec-sim-snapshot", {"--frame", "3", "--out", dir}).err.find("is a directory") != std::string::npos);
  // An output that cannot be written (a folder that does not exist) is exit status 1.
  const ToolRun w = run_tool("taskrec-sim-snapshot", {"--frame", "3", "--out", temp("no_such_dir") + "/x.png"});
  CHECK(w.status == 1);
  CHECK(w.err.find("cannot write") != std::string::npos);
}

TEST_CASE("taskrec-bench dbn: --seconds 0, -1, nan and abc are refused") {
  for (const std::string v : {"0", "-1", "nan", "abc", "inf", "1e999", ""}) {
    CAPTURE(v);
    const ToolRun r = run_tool("taskrec-bench", {"dbn", "--seconds", v});
    CHECK(r.status == 2);
    CHECK(r.err == "taskrec-bench: --seconds " + v + ": expected seconds per case in [0.01, 86400]\n");
  }
}

TEST_CASE("taskrec-depth-skeleton --scenario: --background -1 is refused at once") {
  const std::string scenario = kSource + "/config/scenarios/prepare_tea_1.yaml";
  for (const std::string v : {"-1", "18446744073709551615", "1001", "5x"}) {
    CAPTURE(v);
    const ToolRun r = run_tool("taskrec-depth-skeleton", {"--scenario", scenario, "--background", v}, 10);
    CHECK(r.status == 2);
    CHECK(r.err == "taskrec-depth-skeleton: --background " + v +
                       ": expected a number of empty-kitchen frames in [0, 1000]\n");
  }
  CHECK(run_tool("taskrec-depth-skeleton", {"--scenario", scenario, "--smoothing", "nan"}).status == 2);
  CHECK(run_tool("taskrec-depth-skeleton", {"--scenario", scenario, "--step", "0"}).status == 2);
}

TEST_CASE("taskrec-dbn import breakfast: a tiny groundTruth.tar.gz whose tar header claims a huge entry") {
  // One ustar header claiming 8 GiB - 1 bytes (octal 77777777777), then 10 bytes: gzip makes it ~60 bytes.
  char header[512] = {};
  std::strcpy(header, "groundTruth/P01_cam01_P01_tea.txt");
  std::memcpy(header + 100, "0000644", 7);
  std::memcpy(header + 124, "77777777777", 11);
  header[156] = '0';
  std::memcpy(header + 257, "ustar", 5);
  unsigned sum = 0;
  std::memset(header + 148, ' ', 8);
  for (unsigned char c : header) sum += c;
  std::snprintf(header + 148, 8, "%06o", sum);
  const std::string dir = temp("bf_huge");
  fs::create_directories(dir);
  const std::string archive = dir + "/groundTruth.tar.gz";
  gzFile gz = gzopen(archive.c_str(), "wb");
  REQUIRE(gz != nullptr);
  gzwrite(gz, header, sizeof header);
  gzwrite(gz, "SIL\nSIL\nSI", 10);
  gzclose(gz);
  CHECK(fs::file_size(archive) < 400);
  const ToolRun r = run_tool("taskrec-dbn", {"import", "breakfast", dir, "--out", temp("bf_huge.csv")}, 20);
  CHECK(r.status == 2);
  CHECK(r.err.find(archive + ": truncated tar entry `groundTruth/P01_cam01_P01_tea.txt`: its header says 8589934591 "
                             "bytes, 10 follow") != std::string::npos);
}

TEST_CASE("taskrec-dbn filter and predict: evidence of 1e308 leaves every marginal finite, both engines") {
  const std::string model = kSource + "/config/kitchen.yaml";
  const std::string input = temp("huge_evidence.txt");
  write_bytes(input, "take cup\n{\"action\":{\"take\":1e308,\"release\":1e308},\"object\":{\"cup\":1e308,\"boiler\":1e308}}\n"
                     "release cup\ntake boiler\n");
  for (const std::string engine : {"exact", "bk"}) {
    CAPTURE(engine);
    const ToolRun f = run_tool("taskrec-dbn", {"filter", "--model", model, "--engine", engine, "--input", input});
    CHECK(f.status == 0);
    REQUIRE(lines(f.out) == 4);
    std::istringstream events(f.out);
    for (std::string line; std::getline(events, line);) {
      const JsonValue e = parse_json(line);
      double sum = 0;
      for (const auto& [task, p] : e.at("task").object) {
        CHECK(p.is_number());  // a NaN marginal would be written as null
        sum += p.number;
      }
      CHECK(sum == doctest::Approx(1.0).epsilon(1e-6));
      CHECK(std::isfinite(e.at("log_likelihood").number));
    }
    const ToolRun p = run_tool("taskrec-dbn", {"predict", "--model", model, "--engine", engine, "--input", input});
    CHECK(p.status == 0);
    const JsonValue prediction = parse_json(p.out.substr(0, p.out.find('\n')));
    for (const auto& [task, v] : prediction.at("task").object) CHECK(v.is_number());
  }
}

TEST_CASE("fuzz finding: an ascii PCD whose packed rgb is negative (or a value beyond its type) is refused") {
  // tests/fuzz/regressions/fuzz_pcd/ascii_rgb_negative.pcd, found by fuzz_pcd: `rgb` U 4 = -6711680
  // was converted to uint32 (undefined).
  const std::string found = kSource + "/tests/fuzz/regressions/fuzz_pcd/ascii_rgb_negative.pcd";
  taskrec::tools::PointCloud cloud;
  std::string error;
  CHECK_FALSE(taskrec::tools::read_pcd(found, cloud, error));
  CHECK(error == found + ": line 10: field `rgb` is `-6711680`, beyond what its type U 4 holds");
  // The same for a float beyond float's range, ascii and binary (an F 8 field read into a float).
  const std::string big = temp("float_range.pcd");
  write_bytes(big, pcd("x y z", "4 4 4", "F F F", "1 1 1", "1", "ascii", "0 1e300 1\n"));
  CHECK_FALSE(taskrec::tools::read_pcd(big, cloud, error));
  CHECK(error.find("field `y` is `1e300`, beyond what its type F 4 holds") != std::string::npos);
  std::string record(24, '\0');
  const double huge = 1e300;
  std::memcpy(&record[8], &huge, 8);
  const std::string bin = temp("double_range.pcd");
  write_bytes(bin, pcd("x y z", "8 8 8", "F F F", "1 1 1", "1", "binary", record));
  CHECK_FALSE(taskrec::tools::read_pcd(bin, cloud, error));
  CHECK(error == bin + ": point 0: field `y` is beyond the range of a float");
}

TEST_CASE("the robot's binary taskrec links no OpenCV: --view and --snapshot are refused naming taskrec-view") {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--fast", "--frames", "3", "--view"},
                                               std::vector<std::string>{"--fast", "--frames", "3", "--snapshot",
                                                                        temp_path("snap").string()}}) {
    const ToolRun r = run_tool("taskrec", args);
    CHECK(r.status == 2);
    CHECK(r.err.find("taskrec-view") != std::string::npos);
  }
  // The libraries it loads: none of OpenCV's (their image codecs bring GDAL, docs/benchmarks.md).
  const std::string listing = temp_path("ldd").string();
  if (std::system(("ldd '" + bin("taskrec") + "' > '" + listing + "' 2>&1").c_str()) == 0) {
    const std::string libraries = read_all(listing);
    CHECK(libraries.find("libopencv") == std::string::npos);
    CHECK(libraries.find("libgdal") == std::string::npos);
  }
}

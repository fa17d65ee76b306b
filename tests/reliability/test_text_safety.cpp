// Whatever bytes an input holds: a FIFO where a recording lists a depth file is refused without blocking,
// every event line stays valid UTF-8 JSON, and a message quotes a bounded excerpt of the bad input.
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <filesystem>

#include "firmware_like/events/json_writer.hpp"
#include "firmware_like/io/model_config.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "tests/reliability/reliability_support.hpp"
#include "tools/common/json_reader.hpp"

using namespace taskrec;
using namespace taskrec::testing;
namespace fs = std::filesystem;

namespace {

std::string json_quoted(std::string_view s) {
  char buf[256];
  events::JsonWriter w(buf, sizeof buf);
  w.string(s);
  return std::string(w.view());
}

// A short simulated run recorded into `dir` (fakenect format); false when the recorder did not run.
bool record(const std::string& dir) {
  const ToolRun r = run_tool("taskrec", {"--fast", "--frames", "20", "--record", dir, "--events", dir + ".events"}, 60);
  INFO(r.err);
  return r.status == 0 && fs::exists(dir + "/INDEX.txt");
}

// The depth files INDEX.txt lists, in order.
std::vector<std::string> depth_files(const std::string& dir) {
  std::vector<std::string> out;
  std::istringstream in(read_all(dir + "/INDEX.txt"));
  for (std::string line; std::getline(in, line);)
    if (line.rfind("d-", 0) == 0) out.push_back(line);
  return out;
}

bool valid_utf8_file(const std::string& path) {
  return std::system(("iconv -f UTF-8 -t UTF-8 '" + path + "' > /dev/null 2>&1").c_str()) == 0;
}

}  // namespace

TEST_CASE("JSON strings: valid UTF-8 is kept, every invalid byte becomes U+FFFD") {
  CHECK(json_quoted("tea") == "\"tea\"");
  CHECK(json_quoted("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8d\xb5") == "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8d\xb5\"");
  CHECK(json_quoted("a\xff" "b") == "\"a\\ufffdb\"");                  // a byte that never starts UTF-8
  CHECK(json_quoted("\x80") == "\"\\ufffd\"");                         // a lone continuation byte
  CHECK(json_quoted("\xc0\xaf") == "\"\\ufffd\\ufffd\"");              // an overlong '/'
  CHECK(json_quoted("\xed\xa0\x80") == "\"\\ufffd\\ufffd\\ufffd\"");   // a UTF-16 surrogate
  CHECK(json_quoted("\xf4\x90\x80\x80") == "\"\\ufffd\\ufffd\\ufffd\\ufffd\"");  // above U+10FFFF
  CHECK(json_quoted("\xe2\x82") == "\"\\ufffd\\ufffd\"");              // cut short at the end
  CHECK(json_quoted(std::string("\0\x1f\"\\", 4)) == "\"\\u0000\\u001f\\\"\\\\\"");
}

TEST_CASE("raw files: a FIFO, a directory and a too-large file are refused without blocking") {
  const std::string fifo = temp_path("a.fifo").string();
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string text, error;
  CHECK(hal::read_whole_file(fifo, 1000, text, error) == hal::HalStatus::kCorrupt);
  CHECK(error == fifo + ": is a FIFO, not a regular file");
  std::uint8_t buffer[16];
  std::size_t size = 0;
  char message[256];
  CHECK(hal::read_file(fifo.c_str(), buffer, sizeof buffer, size, message, sizeof message) == hal::HalStatus::kCorrupt);
  CHECK(std::string(message) == fifo + ": is a FIFO, not a regular file");
  fs::remove(fifo);
  CHECK(hal::read_whole_file(fs::temp_directory_path().string(), 1000, text, error) == hal::HalStatus::kCorrupt);
  CHECK(error.find("is a directory, not a regular file") != std::string::npos);
  const std::string big = temp_path("big.txt").string();
  write_bytes(big, std::string(2000, 'x'));
  CHECK(hal::read_whole_file(big, 1000, text, error) == hal::HalStatus::kCorrupt);
  CHECK(error == big + ": 2000 bytes, more than the 1000 this reader accepts");
  CHECK(hal::read_whole_file(big, 2000, text, error) == hal::HalStatus::kOk);
  CHECK(text.size() == 2000);
  fs::remove(big);
}

TEST_CASE("taskrec --replay: a depth file that is a FIFO is refused as not a regular file, the run ends") {
  const std::string dir = temp_path("rec_fifo").string();
  fs::remove_all(dir);
  if (!record(dir)) {
    FAIL("taskrec --record did not make a recording");
    return;
  }
  const auto files = depth_files(dir);
  REQUIRE(files.size() > 5);
  const std::string victim = dir + "/" + files[4];
  fs::remove(victim);
  REQUIRE(::mkfifo(victim.c_str(), 0600) == 0);
  const std::string events = dir + "/replay.jsonl";
  const ToolRun r = run_tool("taskrec", {"--replay", dir, "--fast", "--events", events}, 60);
  CHECK(r.status != 124);  // the time limit did not have to end it
  const std::string e = read_all(events);
  CHECK(e.find(files[4] + ": is a FIFO, not a regular file") != std::string::npos);
  CHECK(e.find("\"type\":\"stats\"") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("taskrec --replay: an INDEX.txt name with non-UTF-8 bytes leaves every event line valid UTF-8 JSON") {
  const std::string dir = temp_path("rec_utf8").string();
  fs::remove_all(dir);
  if (!record(dir)) {
    FAIL("taskrec --record did not make a recording");
    return;
  }
  // A depth frame after the last, whose name ends in bytes that are not UTF-8 (and no such file).
  const auto files = depth_files(dir);
  REQUIRE(!files.empty());
  std::ofstream(dir + "/INDEX.txt", std::ios::app | std::ios::binary) << "d-0.700000-99.pgm\xff\xfe\xc0\x80 \x01" << "\n";
  const std::string events = dir + "/replay.jsonl";
  const ToolRun r = run_tool("taskrec", {"--replay", dir, "--fast", "--events", events}, 60);
  CHECK(r.status != 124);
  REQUIRE(fs::exists(events));
  CHECK(valid_utf8_file(events));
  std::istringstream in(read_all(events));
  std::size_t n = 0, with_name = 0;
  for (std::string line; std::getline(in, line); ++n) {
    CAPTURE(line);
    const tools::JsonValue v = tools::parse_json(line);
    if (line.find("d-0.700000-99.pgm") != std::string::npos) {
      ++with_name;
      CHECK(line.find("d-0.700000-99.pgm\\ufffd\\ufffd\\ufffd\\ufffd \\u0001") != std::string::npos);
    }
  }
  CHECK(n > 20);
  CHECK(with_name >= 1);
  fs::remove_all(dir);
}

TEST_CASE("messages quote a bounded excerpt: a 1 MB label does not come back as a 1 MB line") {
  CHECK(hal::excerpt(std::string(1 << 20, 'a')).size() < 100);
  CHECK(hal::excerpt(std::string(1 << 20, 'a')).find("...(1048576 bytes)") != std::string::npos);
  CHECK(hal::excerpt(std::string("a\0b\xff\n", 5)) == "a\\0b\\xff\\n");
  const std::string model = std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml";
  const std::string input = temp_path("mega_label.txt").string();
  write_bytes(input, "take " + std::string(1 << 20, 'x') + "\n");
  const ToolRun r = run_tool("taskrec-dbn", {"filter", "--model", model, "--input", input});
  CHECK(r.status == 2);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.size() < 300);
  CHECK(r.err.find("unknown object `xxxx") != std::string::npos);
  // The same in a corpus file.
  const std::string corpus = temp_path("mega_label.csv").string();
  write_bytes(corpus, "sequence,task,group,action,object\ns1,tea,p1,take," + std::string(1 << 20, 'y') + "\n");
  const ToolRun t = run_tool("taskrec-dbn", {"train", "--corpus", corpus, "--out", temp_path("mega.yaml").string()});
  CHECK(t.status == 2);
  CHECK(lines(t.err) == 1);
  CHECK(t.err.size() < 400);
  fs::remove(input);
  fs::remove(corpus);
}

TEST_CASE("a NUL inside a number is reported as such") {
  // In YAML (the model file).
  const std::string kitchen = read_all(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml");
  std::string text = kitchen;
  const std::size_t at = text.find("\n  alpha:") + 1;
  REQUIRE(at != 0);
  const std::size_t end = text.find('\n', at);
  text.replace(at, end - at, std::string("  alpha: 0.5\0" "1", 14));
  io::YamlNode root;
  std::string error;
  REQUIRE_MESSAGE(io::parse_yaml(text, "m.yaml", root, error), error);
  io::ModelConfig cfg;
  CHECK_FALSE(io::model_from_yaml(root, "m.yaml", cfg, error));
  CHECK(error.find("a NUL byte at offset 3 inside the number") != std::string::npos);
  CHECK(error.find("0.5\\01") != std::string::npos);
  // In the soft evidence of taskrec-dbn filter.
  const std::string input = temp_path("nul_number.txt").string();
  write_bytes(input, std::string("{\"action\":{\"take\":0.5\0}, \"object\":\"cup\"}\n", 40));
  const ToolRun r = run_tool("taskrec-dbn", {"filter", "--model", std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml",
                                             "--input", input});
  CHECK(r.status == 2);
  CHECK(r.err.find(":1: column 22: a NUL byte inside a number") != std::string::npos);
  fs::remove(input);
}

// Golden events: the four scenarios through the `taskrec` binary's body (--fast, real perception, --record),
// and the replay of each recording, must write the events held in tests/loop/golden/, byte for byte, every
// line but the final `stats` event's timings, and print the same summary (but its timings) (its cycle and stage times, overruns and wall time, which depend
// on the machine). The digests were made from the loop before its stages were split into components; a
// digest per event type says which kind of event changed.
//
// Regenerate (only for an intended change, listed in docs/loop.md):
//   TASKREC_GOLDEN_WRITE=1 build/bin/taskrec_loop_tests -tc='golden*'
// TASKREC_GOLDEN_COPY=DIR also keeps the full events of each run there (to diff against a later run).
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "firmware_like/app/taskrec_app.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;

namespace {

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The stats event with its machine-dependent figures replaced by `_`.
// (Written out rather than with std::regex: g++ 12 warns inside <regex> under the sanitizers, and CI builds
// them with -Werror.)
std::string canonical_stats(const std::string& line) {
  static const char* const kTimings[] = {"p50", "p99", "max", "mean", "p50_us", "p99_us", "max_us", "share",
                                         "overruns", "wall_s"};
  const auto is_number_char = [](char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '.' || c == 'e' || c == 'E' || c == '+';
  };
  std::string out;
  std::size_t k = 0;
  while (k < line.size()) {
    bool replaced = false;
    if (line[k] == '"') {
      for (const char* name : kTimings) {
        const std::string key = std::string("\"") + name + "\":";
        if (line.compare(k, key.size(), key) == 0 && k + key.size() < line.size() &&
            is_number_char(line[k + key.size()])) {
          std::size_t e = k + key.size();
          while (e < line.size() && is_number_char(line[e])) ++e;
          out += key + "_";
          k = e;
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += line[k++];
  }
  return out;
}

// "N overruns" with N replaced by `_`.
std::string mask_overruns(const std::string& line) {
  const std::size_t at = line.find(" overruns");
  if (at == std::string::npos) return line;
  std::size_t b = at;
  while (b > 0 && line[b - 1] >= '0' && line[b - 1] <= '9') --b;
  if (b == at) return line;
  return line.substr(0, b) + "_" + line.substr(at);
}

std::string event_type(const std::string& line) {
  const auto k = line.find("\"type\":\"");
  if (k == std::string::npos) return "?";
  const auto e = line.find('"', k + 8);
  return line.substr(k + 8, e - k - 8);
}

// "RUN TYPE COUNT DIGEST" rows: one per event type and one `all` over every line in order.
std::string digests(const std::string& run, const std::string& events) {
  std::map<std::string, std::pair<std::size_t, std::uint64_t>> by_type;
  std::pair<std::size_t, std::uint64_t> all{0, 14695981039346656037ull};
  const auto ls = testing::lines(events);
  for (std::size_t k = 0; k < ls.size(); ++k) {
    const std::string type = event_type(ls[k]);
    const std::string line = (k + 1 == ls.size() && type == "stats") ? canonical_stats(ls[k]) : ls[k];
    auto& t = by_type.try_emplace(type, 0, 14695981039346656037ull).first->second;
    ++t.first;
    t.second = fnv1a(t.second, line + "\n");
    ++all.first;
    all.second = fnv1a(all.second, line + "\n");
  }
  std::ostringstream out;
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(all.second));
  out << run << " all " << all.first << " " << hex << "\n";
  for (const auto& [type, t] : by_type) {
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(t.second));
    out << run << " " << type << " " << t.first << " " << hex << "\n";
  }
  return out.str();
}

// The run's summary without its timings: the frames and faults line (overruns replaced by `_`), the task
// and the observations lines.
std::string summary_rows(const std::string& run, const std::string& summary) {
  std::string out;
  for (const auto& line : testing::lines(summary)) {
    if (line.rfind("  frames ", 0) == 0 || line.rfind("  task ", 0) == 0 || line.rfind("  observations:", 0) == 0)
      out += run + " summary" + mask_overruns(line) + "\n";
  }
  return out;
}

int run_app(const std::vector<std::string>& args, std::string& summary) {
  std::ostringstream o, e;
  const int rc = app::run_taskrec(args, o, e, nullptr);
  if (rc != 0) MESSAGE(e.str());
  summary = o.str();
  return rc;
}

void check_golden(const std::string& name) {
  testing::TempDir dir("golden-" + name);
  const std::string scenario = std::string(TASKREC_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
  std::string live_summary, replay_summary;
  REQUIRE(run_app({"--scenario", scenario, "--fast", "--events", dir / "live.jsonl", "--record", dir / "rec"},
                  live_summary) == 0);
  REQUIRE(run_app({"--replay", dir / "rec", "--fast", "--events", dir / "replay.jsonl"}, replay_summary) == 0);
  std::filesystem::remove_all(dir / "rec");  // a whole scenario's frames: do not keep them in /tmp
  const std::string live = testing::read_text(dir / "live.jsonl"), replay = testing::read_text(dir / "replay.jsonl");
  const std::string actual = digests("live", live) + summary_rows("live", live_summary) + digests("replay", replay) +
                             summary_rows("replay", replay_summary);
  const std::string golden_path = std::string(TASKREC_SOURCE_DIR) + "/tests/loop/golden/" + name + ".txt";
  if (const char* copy = std::getenv("TASKREC_GOLDEN_COPY")) {
    std::filesystem::create_directories(copy);
    std::filesystem::copy_file(dir / "live.jsonl", std::filesystem::path(copy) / (name + "_live.jsonl"),
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(dir / "replay.jsonl", std::filesystem::path(copy) / (name + "_replay.jsonl"),
                               std::filesystem::copy_options::overwrite_existing);
  }
  if (std::getenv("TASKREC_GOLDEN_WRITE")) {
    std::ofstream(golden_path) << actual;
    MESSAGE("wrote " << golden_path);
    return;
  }
  const std::string golden = testing::read_text(golden_path);
  if (golden != actual) {
    const auto keep = std::filesystem::temp_directory_path() / ("taskrec_golden_" + name + "_live.jsonl");
    std::filesystem::copy_file(dir / "live.jsonl", keep, std::filesystem::copy_options::overwrite_existing);
    MESSAGE("the events differ from " << golden_path << "; this run's live events kept in " << keep.string());
  }
  CHECK(golden == actual);
}

}  // namespace

TEST_CASE("golden events: prepare_tea_1 and its replay") { check_golden("prepare_tea_1"); }
TEST_CASE("golden events: prepare_tea_2 and its replay") { check_golden("prepare_tea_2"); }
TEST_CASE("golden events: prepare_food and its replay") { check_golden("prepare_food"); }
TEST_CASE("golden events: prepare_coffee_milk and its replay") { check_golden("prepare_coffee_milk"); }

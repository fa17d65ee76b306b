// The events as a schema (firmware_like/events/loop_events.hpp): every event of a run, real perception
// with faults injected and the oracle, has exactly the fields kEventSchema lists for its type, in that
// order (optional ones may be absent), and README's event table names every field of every type.
#include <doctest/doctest.h>

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "firmware_like/events/loop_events.hpp"
#include "tests/loop/loop_support.hpp"

using namespace taskrec;

namespace {

// The top-level keys of one JSON object line, in order.
std::vector<std::string> top_keys(const std::string& line) {
  std::vector<std::string> keys;
  int depth = 0;
  bool in_string = false, expect_key = false;
  std::string current;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (in_string) {
      if (c == '\\') {
        ++k;
      } else if (c == '"') {
        in_string = false;
        if (expect_key) keys.push_back(current);
        expect_key = false;
      } else if (expect_key) {
        current += c;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      current.clear();
      expect_key = depth == 1 && (line[k - 1] == '{' || line[k - 1] == ',');
    } else if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return keys;
}

struct Field {
  std::string name;
  bool optional = false;
};

std::map<std::string, std::vector<Field>> schema() {
  std::map<std::string, std::vector<Field>> out;
  for (std::size_t k = 0; k < events::kEventSchemaCount; ++k) {
    std::istringstream in(events::kEventSchema[k].fields);
    std::vector<Field> fields;
    for (std::string f; in >> f;) fields.push_back(f[0] == '?' ? Field{f.substr(1), true} : Field{f, false});
    out[events::kEventSchema[k].type] = fields;
  }
  return out;
}

// Whether `keys` is the schema's list with only optional fields left out.
bool matches(const std::vector<std::string>& keys, const std::vector<Field>& fields) {
  std::size_t k = 0;
  for (const Field& f : fields) {
    if (k < keys.size() && keys[k] == f.name) {
      ++k;
    } else if (!f.optional) {
      return false;
    }
  }
  return k == keys.size();
}

std::set<std::string> check_run(const std::string& events) {
  const auto s = schema();
  std::set<std::string> seen;
  for (const auto& line : testing::lines(events)) {
    const auto keys = top_keys(line);
    REQUIRE(keys.size() >= 2);
    const auto type_start = line.find("\"type\":\"") + 8;
    const std::string type = line.substr(type_start, line.find('"', type_start) - type_start);
    const auto it = s.find(type);
    REQUIRE_MESSAGE(it != s.end(), "an event type the schema lacks: " << type);
    CHECK_MESSAGE(matches(keys, it->second), "not the schema's fields: " << line);
    seen.insert(type);
  }
  return seen;
}

}  // namespace

TEST_CASE("event schema: every event of a run with real perception and faults has its type's fields") {
  auto scenario = testing::scenario_text(
      "name: s\nseed: 3\nscript: [start 10, point 10, take cup 20, release cup 20, point 10, take tea_box 20, "
      "release tea_box 20]\n"
      "faults:\n  - frame: 30\n    kind: drop\n    frames: 2\n  - frame: 50\n    kind: zero_depth\n");
  const auto r = testing::run_sim(scenario, "", nullptr, testing::default_config());
  const auto seen = check_run(r.events);
  for (const char* type : {"frame", "fault", "action", "objects", "tracked", "observation", "step", "stats"}) {
    CHECK_MESSAGE(seen.count(type) == 1, type);
  }
}

TEST_CASE("event schema: the oracle's observations have their type's fields") {
  const auto r = testing::run_sim(testing::short_scenario());
  const auto seen = check_run(r.events);
  CHECK(seen.count("observation") == 1);
}

TEST_CASE("event schema: README's event table names every field of every event type") {
  const std::string readme = testing::read_text(std::string(TASKREC_SOURCE_DIR) + "/README.md");
  const auto all = schema();
  for (const auto& [type, fields] : all) {
    if (type == "step" || type == "skip") continue;  // the step event's own table and example, above it
    const std::string row_start = "| `" + type + "` |";
    const auto at = readme.find(row_start);
    REQUIRE_MESSAGE(at != std::string::npos, "README has no row for " << type);
    const std::string row = readme.substr(at, readme.find('\n', at) - at);
    for (const Field& f : fields) {
      // type, seq, cycle and frame: in every event, named in the table's preamble.
      if (f.name == "type" || f.name == "seq" || f.name == "cycle" || f.name == "frame") continue;
      CHECK_MESSAGE(row.find("`" + f.name + "`") != std::string::npos, "README's " << type << " row lacks `" << f.name << "`");
    }
  }
  // And the step event's fields in its own table.
  for (const Field& f : all.at("step")) {
    if (f.name == "type" || f.name == "seq") continue;
    CHECK_MESSAGE(readme.find("| `" + f.name + "` |") != std::string::npos, "README's step table lacks " << f.name);
  }
}

// Two Kinects (the paper's set-up): the person camera's skeleton, brought into the table camera's frame
// through the two poses, is the skeleton the table camera alone gives (the same simulated scene seen twice).
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>

#include "firmware_like/app/taskrec_app.hpp"
#include "tests/loop/loop_support.hpp"
#include "tools/common/json_reader.hpp"

using namespace taskrec;

namespace {

std::string without_two_kinect_parts(const std::string& text) {
  std::string out;
  bool skip = false;
  int header = 0;
  for (const auto& line : testing::lines(text)) {
    if (line.rfind("#", 0) == 0 && out.empty() && header >= 0) {
      ++header;  // the header comment differs: it says which file it is
      continue;
    }
    header = -1;
    if (line.find("- name: grab_person") != std::string::npos) {
      skip = true;
      continue;
    }
    if (skip && line.find("- name:") == std::string::npos && line.rfind("      ", 0) == 0) continue;
    skip = false;
    if (line.rfind("# The second Kinect", 0) == 0) break;
    out += line + "\n";
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::vector<tools::JsonValue> frame_skeletons(const std::string& events) {
  std::vector<tools::JsonValue> out;
  for (const auto& line : testing::lines(events)) {
    if (line.find("\"type\":\"frame\"") == std::string::npos) continue;
    out.push_back(tools::parse_json(line).at("skeleton"));
  }
  return out;
}

}  // namespace

TEST_CASE("config/runtime_two_kinects.yaml is runtime.yaml plus the person camera, nothing else") {
  const std::string one = testing::read_text(std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml");
  const std::string two = testing::read_text(std::string(TASKREC_SOURCE_DIR) + "/config/runtime_two_kinects.yaml");
  CHECK(without_two_kinect_parts(two) == without_two_kinect_parts(one));
  io::RuntimeConfig c;
  std::string error;
  REQUIRE_MESSAGE(io::load_runtime_config(std::string(TASKREC_SOURCE_DIR) + "/config/runtime_two_kinects.yaml", c,
                                          error), error);
  CHECK(c.person_camera.present);
  CHECK(c.person_camera.device_index == 1);
  CHECK(c.stage("grab_person") != nullptr);
}

TEST_CASE("two Kinects in simulation: the person camera's skeleton in the table camera's frame is the table camera's") {
  testing::TempDir dir("two-kinects");
  std::ostringstream o1, e1, o2, e2;
  const std::string two = std::string(TASKREC_SOURCE_DIR) + "/config/runtime_two_kinects.yaml";
  REQUIRE_MESSAGE(app::run_taskrec({"--fast", "--frames", "90", "--events", dir / "one.jsonl"}, o1, e1, nullptr) == 0,
                  e1.str());
  REQUIRE_MESSAGE(app::run_taskrec({"--config", two, "--fast", "--frames", "90", "--events", dir / "two.jsonl"}, o2,
                                   e2, nullptr) == 0,
                  e2.str());
  const auto a = frame_skeletons(testing::read_text(dir / "one.jsonl"));
  const auto b = frame_skeletons(testing::read_text(dir / "two.jsonl"));
  REQUIRE(a.size() == 90);
  REQUIRE(b.size() == a.size());
  double worst = 0;
  for (std::size_t f = 0; f < a.size(); ++f) {
    REQUIRE(a[f].is_object());
    REQUIRE(b[f].is_object());
    for (const char* joint : {"right_hand", "left_hand", "right_elbow", "left_elbow", "torso"}) {
      for (std::size_t k = 0; k < 3; ++k) {
        worst = std::max(worst, std::abs(a[f].at(joint).array[k].number - b[f].at(joint).array[k].number));
      }
    }
  }
  // The events round to 1 mm; float arithmetic through two poses adds far less.
  CHECK(worst <= 0.0011);
  // The person camera was grabbed every cycle.
  const std::string last = testing::lines(testing::read_text(dir / "two.jsonl")).back();
  CHECK(last.find("\"grab_person\":{\"enabled\":true,\"divider\":1,\"budget_us\":8000,\"runs\":90,") !=
        std::string::npos);
}

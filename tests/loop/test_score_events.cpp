// taskrec-score's scoring (tools/score/score_events.hpp) on hand-written events against a hand-written truth:
// which observations are right, before and after the DBN's correction, counted by hand.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "tests/loop/loop_support.hpp"
#include "tools/score/score_events.hpp"

using namespace taskrec;

namespace {

// Frames 0-9 rest, 10-29 take cup, 30-39 rest, 40-59 release cup, 60-79 pour boiler (into nothing held:
// the truth's object is the boiler), 80-99 rest. Objects: 0 cup, 1 boiler, 2 apple.
class HandTruth final : public hal::GroundTruthSource {
 public:
  hal::HalStatus truth(std::uint64_t f, hal::GroundTruth& out) override {
    if (f >= 100) return hal::HalStatus::kNoFrame;
    out = hal::GroundTruth{};
    out.frame = f;
    const auto set = [&](hal::Gesture g, int object) {
      out.gesture = g;
      out.gesture_object = object;
    };
    if (f >= 10 && f < 30) set(hal::Gesture::kTake, 0);
    if (f >= 40 && f < 60) set(hal::Gesture::kRelease, 0);
    if (f >= 60 && f < 80) set(hal::Gesture::kPour, 1);
    // The subtask: the last (action, object) gesture begun.
    if (f >= 10) out.subtask_action = static_cast<int>(hal::Gesture::kTake), out.subtask_object = 0;
    if (f >= 40) out.subtask_action = static_cast<int>(hal::Gesture::kRelease), out.subtask_object = 0;
    if (f >= 60) out.subtask_action = static_cast<int>(hal::Gesture::kPour), out.subtask_object = 1;
    return hal::HalStatus::kOk;
  }
  std::size_t object_count() const override { return 3; }
  const char* object_name(std::size_t k) const override {
    static const char* names[] = {"cup", "boiler", "apple"};
    return names[k];
  }
};

std::string observation(int frame, int start, int end, const char* source, const char* action, const char* object) {
  return std::string("{\"type\":\"observation\",\"seq\":0,\"cycle\":") + std::to_string(frame) +
         ",\"frame\":" + std::to_string(frame) + ",\"perception\":\"real\",\"source\":\"" + source +
         "\",\"action\":\"" + action + "\",\"object\":\"" + object + "\",\"start_frame\":" + std::to_string(start) +
         ",\"end_frame\":" + std::to_string(end) + "}";
}

std::string step(const char* action, const char* object) {
  return std::string("{\"type\":\"step\",\"seq\":0,\"t\":1,\"corrected\":{\"action\":{\"label\":\"") + action +
         "\",\"p\":0.9},\"object\":{\"label\":\"" + object + "\",\"p\":0.9}}}";
}

}  // namespace

TEST_CASE("taskrec-score: hand-written observations against a hand-written truth, counted by hand") {
  HandTruth truth;
  const std::vector<std::string> lines = {
      "{\"type\":\"frame\",\"seq\":0,\"cycle\":0,\"frame\":0}",
      observation(33, 12, 28, "gesture", "take", "cup"),   // right
      step("take", "cup"),                                 // and right after the correction
      observation(62, 41, 58, "gesture", "release", "apple"),  // the action right, the object wrong
      step("release", "cup"),                              // the correction makes it right
      observation(85, 60, 79, "gesture", "cut", "boiler"),  // the action wrong (no cut in [60, 79])
      "{\"type\":\"skip\",\"seq\":0,\"t\":2}",            // not accepted: no corrected labels
      observation(95, 30, 94, "inferred", "release", "cup"),  // release lies in [30, 94]: right
      "{\"type\":\"stats\",\"seq\":9,\"frames\":100}",
  };
  const tools::EventScores s = tools::score_events(lines, "hand.jsonl", testing::kitchen_model().model, truth);
  REQUIRE(s.observations.size() == 4);
  CHECK(s.frames == 100);
  CHECK(s.scores.scored == 4);
  CHECK(s.scores.correct == 2);
  CHECK(s.scores.action_correct == 3);
  CHECK(s.scores.object_correct == 3);  // take cup, cut boiler (the middle frame's pour boiler), release cup
  CHECK(s.scores.corrected_correct == 2);  // the take and the corrected release; the cut was skipped
  CHECK(s.scores.true_subtasks == 3);      // take cup, release cup, pour boiler
  CHECK(s.observations[0].verdict.correct);
  CHECK_FALSE(s.observations[1].verdict.correct);
  CHECK(s.observations[1].corrected_object == "cup");
  CHECK_FALSE(s.observations[2].verdict.correct);
  CHECK_FALSE(s.observations[2].accepted);
  CHECK(s.observations[3].verdict.correct);
  CHECK(s.observations[3].source == "inferred");
}

TEST_CASE("taskrec-score: a line that is not an event is refused with its file and line") {
  HandTruth truth;
  const std::vector<std::string> lines = {"{\"type\":\"frame\",\"frame\":0}", "not json"};
  CHECK_THROWS_WITH_AS(tools::score_events(lines, "bad.jsonl", testing::kitchen_model().model, truth),
                       doctest::Contains("bad.jsonl:2:"), std::runtime_error);
  const std::vector<std::string> no_frames = {"{\"type\":\"observation\",\"frame\":3,\"perception\":\"real\"}"};
  CHECK_THROWS_WITH_AS(tools::score_events(no_frames, "bad.jsonl", testing::kitchen_model().model, truth),
                       doctest::Contains("bad.jsonl:1: observation without `start_frame`"), std::runtime_error);
}

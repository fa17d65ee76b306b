#include "tools/corpus/recordings_corpus.hpp"

#include <filesystem>

#include "hal/common/kinect_model.hpp"
#include "hal/replay/labels.hpp"
#include "hal/replay/replay_recording.hpp"

namespace taskrec::corpus {

namespace {

// The DBN's actions among the gestures (config/kitchen.yaml `actions`): the rest are control gestures.
bool is_step(hal::Gesture g) {
  return g == hal::Gesture::kTake || g == hal::Gesture::kRelease || g == hal::Gesture::kPour || g == hal::Gesture::kCut;
}

}  // namespace

Corpus corpus_from_recordings(const std::vector<std::string>& dirs) {
  Corpus c;
  c.source = dirs.size() == 1 ? dirs[0] : std::to_string(dirs.size()) + " recordings";
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw CorpusError(dir + ": not a recording folder");
    // The frames only, to check the labels against: the default Kinect model suffices.
    hal::ReplayRecording replay(dir, hal::KinectModel{}, nullptr);
    if (replay.open() != hal::HalStatus::kOk) throw CorpusError(replay.last_error());
    hal::RecordingLabels labels;
    std::string error;
    if (hal::read_labels(dir, replay.frame_numbers(), labels, error) != hal::HalStatus::kOk) throw CorpusError(error);
    const std::string path = dir + "/labels.txt";
    if (!labels.has_labels) throw CorpusError(path + ": absent (the recording's task and gesture segments, docs/hal.md)");
    Sequence s;
    s.id = std::filesystem::path(dir).filename().string();
    if (s.id.empty()) s.id = std::filesystem::path(dir).parent_path().filename().string();
    // Two recordings of the same folder name in different places are two sequences.
    for (const Sequence& other : c.sequences) {
      if (other.id == s.id) s.id.append("_").append(std::to_string(c.sequences.size() + 1));
    }
    s.task = labels.task;
    s.group = s.id;
    for (const hal::LabelSegment& seg : labels.segments) {
      if (!is_step(seg.gesture)) continue;
      if (seg.object.empty()) {
        throw CorpusError(path + ":" + std::to_string(seg.line) + ": `" +
                          hal::kGestureNames[static_cast<std::size_t>(seg.gesture)] + "` is a step of the task and needs its object");
      }
      ++c.rows;
      if (!append_step(s, Step{hal::kGestureNames[static_cast<std::size_t>(seg.gesture)], seg.object})) ++c.merged;
    }
    if (s.steps.empty()) throw CorpusError(path + ": no step (take, release, pour or cut with an object)");
    for (const std::string& e : {check_id(s.id, "sequence"), check_label(s.task, "task")}) {
      if (!e.empty()) throw CorpusError(dir + ": " + e);
    }
    c.sequences.push_back(std::move(s));
  }
  return c;
}

}  // namespace taskrec::corpus

#pragma once
// A reader of the MSRC-12 Kinect gesture dataset (Fothergill et al., CHI 2012; the shared copy's README):
// `<name>.csv` skeleton frames (time in microseconds, then 20 joints x (x, y, z, w) in metres) and
// `<name>.tagstream` action points. Maps the 20 Kinect SDK joints to the paper's five: right hand (11), left
// hand (7), right elbow (9), left elbow (5) and torso (1, SPINE). Tools-side: throws std::runtime_error
// naming the file and line on malformed input.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/actions/features.hpp"

namespace taskrec::tools {

struct Msrc12Sequence {
  std::string name;              // e.g. P1_1_3_p19
  int gesture = 0;               // 1..12 (G1..G12), from the file name
  int performer = 0;             // from the file name (p19 -> 19)
  std::vector<actions::BodyPose> poses;   // one per csv line; an all-zero frame is untracked
  std::vector<std::int64_t> time_us;
  std::vector<std::size_t> action_frames;  // the frame nearest each tagged action point
};

// Reads `<stem>.csv` and `<stem>.tagstream`. A line with other than 81 numbers, a value that is not a
// number (NaN included), an all-zero joint in a tracked frame, or a tag of another gesture is an error.
Msrc12Sequence read_msrc12_sequence(const std::string& stem);

// Every `P<A>_<B>_<G>_p<D>.csv` of a folder (with its tagstream), sorted by name. Throws when none is found.
std::vector<Msrc12Sequence> read_msrc12_folder(const std::string& dir);

// One segmented instance: frames [begin, end) of sequence `sequence` around the action point `action`.
struct GestureInstance {
  std::size_t sequence = 0;
  int gesture = 0;
  int performer = 0;
  std::size_t begin = 0, end = 0, action = 0;
};

// The segmentation rule (docs/actions.md): from `before` frames before each action point to `after` frames
// after it, cut at the midpoint to the neighbouring action points and at the ends of the sequence.
std::vector<GestureInstance> segment_instances(const std::vector<Msrc12Sequence>& sequences, std::size_t before,
                                               std::size_t after);

// The motion features of frames [begin, end) of a sequence that have them (status kOk), flattened, and how
// many frames had none.
struct InstanceFeatures {
  std::vector<double> values;
  std::size_t frames = 0;
  std::size_t skipped = 0;
};
// `smoothing`: frames of the joints' moving average before the features (actions::PoseSmoother), 1 none.
InstanceFeatures instance_features(const Msrc12Sequence& sequence, std::size_t begin, std::size_t end,
                                   std::size_t smoothing = 1);

}  // namespace taskrec::tools

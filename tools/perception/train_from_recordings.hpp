#pragma once
// taskrec-train-objects --recordings: the recogniser trained on the labelled object views of recordings
// (objects.txt, docs/hal.md) only, without the simulator. Tool code.
#include <iosfwd>
#include <string>
#include <vector>

#include "tools/perception/svm_train.hpp"

namespace taskrec::tools {

struct RecordingTrainOptions {
  std::vector<std::string> dirs;  // the recordings
  std::string config;             // the runtime configuration: the Kinect's model and the segmentation
  std::string out;                // the model file written
  SvmTrainOptions svm;
  // With at least kMinHeldOutViews views of every label, every hold_every-th view of each label (in the
  // recordings' order) is held out to score a model trained on the others; the model written is then
  // trained on all of them.
  unsigned hold_every = 4;
  // Labels left out of teaching (the open-set check): their views are not trained on, only scored, and
  // should come out unknown.
  std::vector<std::string> leave_out;
};

inline constexpr std::size_t kMinHeldOutViews = 5;

// The unknown threshold is the kUnknownQuantile of the held-out views' distances to the nearest support
// vector of the model trained without them; without held-out views the model never says unknown.
// Trains and writes the model; the report goes to `out`, one line for a failure to `err`. Returns the
// exit status: 0, 2 for bad input (a recording, its labels, too few views or labels), 1 when the model
// cannot be trained or written.
int train_objects_from_recordings(const RecordingTrainOptions& options, std::ostream& out, std::ostream& err);

}  // namespace taskrec::tools

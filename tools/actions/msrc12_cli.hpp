#pragma once
// The MSRC-12 part of taskrec-train-gestures, callable in-process (tests pass their own streams):
// - a protocol (leave-one-subject-out with the inner choice of settings, cross-performer, leave-one-out)
//   on a folder of MSRC-12 files, printed as text or JSON with the settings chosen per fold;
// - `save`: models trained on every subject of the folder, the settings chosen by leave-one-subject-out
//   over those subjects, written in config/gestures.yaml's format (firmware_like/io/gesture_config.hpp),
//   one model per gesture named G1..G12;
// - `evaluate`: such a file scored on the segmented instances of the folder,
//   {"accuracy": ..., "instances": ...}.
// Exit status 0; 2 for bad input (a folder without MSRC-12 files, a malformed data or model file, a model
// set that does not cover the data's gestures), one line naming the file and line or field; 1 when an
// output cannot be written.
#include <iosfwd>
#include <string>
#include <vector>

#include "firmware_like/events/json_writer.hpp"
#include "tools/actions/gesture_eval.hpp"

namespace taskrec::tools {

struct Msrc12CliOptions {
  std::string dir;                 // the MSRC-12 folder
  GestureEvalOptions eval;         // protocol, settings or grid, segmentation
  bool run_protocol = true;        // with `save`: only when a protocol was asked for
  bool json = false;
  std::string save_path;           // write the models trained on the whole folder
  std::string evaluate_path;       // score a saved model file instead of training
  std::string command_line;        // recorded in the saved file's comment
};

// `"confusion": [[...], ...]`, rows true, columns predicted.
void write_confusion(events::JsonWriter& w, const std::vector<std::vector<int>>& confusion);

int msrc12_main(const Msrc12CliOptions& options, std::ostream& out, std::ostream& err);

}  // namespace taskrec::tools

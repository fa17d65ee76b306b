#pragma once
// The gesture models of the runtime: config/gestures.yaml, written by taskrec-train-gestures and
// read at init. Start-up code: allocates, reports errors as values "<file>:<line>: <what>" naming the
// field, never throws. The format (config/gestures.yaml's header documents it too):
//
//   gestures:
//     features: 16            # values per frame (algo/actions/features.hpp kMotionFeatures)
//     window: 45              # frames of the sliding window, [1, 120]
//     smoothing: 5            # frames of the joints' moving average before the features, [1, 8]
//     threshold_bias: 0.4     # nats per frame added to the threshold model, [-50, 50]
//     temperature: 0.3        # nats per frame of the n-best posteriors, [0, 1000]; 0 = exact posterior
//     idle: rest              # the gesture never spotted as an event ("" none)
//     spotter:                # algo/actions/spotter.hpp
//       min_frames: 8         # shortest execution reported, [1, 1000]
//       release_frames: 4     # frames another path may lead before an execution ends, [0, 30]
//       threshold_bias: 0     # nats per frame added to the spotting network's filler, [-50, 50]
//       suppress_overlap: 0.5 # optional: two executions overlapping by more than this share of the
//                             # shorter are one, the more confident kept, [0, 1], 1 off (default 0.5)
//       hold_frames: 8        # optional: frames an execution waits for an overlapping one, [0, 120] (8)
//       entry_penalty: 40     # optional: nats charged when a path enters a gesture, [0, 1000] (0)
//     models:
//       - name: take
//         states: 8
//         mixtures: 2                 # optional: Gaussian components per state, [1, 4] (default 1)
//         stay: [a_00, a_11, ...]     # self-transition of each state, (0, 1]; the last state's is 1
//         weight:                     # only with mixtures > 1: per state, the components' weights
//           - [w_00, w_01]            # (each in [0, 1], summing to 1)
//         mean:                       # one flow list of `features` numbers per state, or with mixtures
//           - [...]                   # per (state, component): state 0's components, then state 1's...
//         variance:                   # the same, every value > 0
//           - [...]
#include <string>
#include <vector>

#include "algo/actions/gesture_pipeline.hpp"
#include "algo/actions/hmm.hpp"
#include "firmware_like/io/yaml_lite.hpp"

namespace taskrec::io {

struct GestureConfig {
  std::string path;
  std::vector<std::string> names;            // one per model, in the file's order
  std::vector<actions::GaussianHmm> models;  // left-to-right, start in state 0
  actions::GesturePipelineOptions options;   // window, calibration, spotter (idle from `idle`)
  std::string idle;                          // the name of options.spotter.idle_gesture, "" none
};

// Reads a gesture file. Returns false with `error` set ("<file>:<line>: <what>") on any problem.
bool load_gesture_config(const std::string& path, GestureConfig& out, std::string& error);
bool gesture_config_from_yaml(const YamlNode& root, const std::string& file, GestureConfig& out,
                              std::string& error);
// The file's text; `comment` (lines, without '#') goes first. Numbers keep 9 significant digits.
std::string gesture_config_to_yaml(const GestureConfig& config, const std::string& comment);

}  // namespace taskrec::io

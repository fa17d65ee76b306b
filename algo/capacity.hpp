#pragma once
// Every capacity of taskrec in one place, each with the reason for its value.
//
// Tables are sized to the loaded model at start-up (the only time anything allocates) and a model that
// would exceed one of these bounds is refused at load with a message that names the bound. The bounds are
// compile-time constants so that the worst-case memory of the runtime is known before it runs.
#include <cstddef>

namespace taskrec::capacity {

// --- Task DBN --------------------------------------------------------------------------------------------
// Tasks: the paper has 3, Breakfast 10, EGTEA Gaze+ 7; the benchmark's largest synthetic model has 64.
inline constexpr std::size_t kMaxTasks = 64;
// Subtasks, (action, object) pairs plus `nothing`: the paper has 21, Breakfast 48, the benchmark 2048,
// EPIC-KITCHENS-100's validation split about 3,000 distinct (verb, noun) pairs.
inline constexpr std::size_t kMaxSubtasks = 4096;
// Object labels the DBN observes (including `none`): the paper has 10, EPIC-KITCHENS-100 300 nouns.
inline constexpr std::size_t kMaxObjects = 320;
// Action labels the DBN observes (including `none`): the paper has 4, EPIC-KITCHENS-100 97 verbs.
inline constexpr std::size_t kMaxActions = 128;
// Listed (non-background) subtask transitions summed over all subtasks, per task: 8 successors for each
// of 4096 subtasks. A learned model lists the transitions seen in training; the rest is smoothing mass.
inline constexpr std::size_t kMaxSuccessorEntries = 8 * kMaxSubtasks * 4;
// Entries of a dense table: |T|·|S|² for subtask transitions. 16 Mi doubles = 128 MiB; past that a
// model must use sparse storage (|T| = 64, |S| = 2048 dense would need 2 GiB).
inline constexpr std::size_t kMaxDenseEntries = std::size_t{16} << 20;
// Prediction horizon of n-step marginals and of the most probable remaining sequence: the longest
// Breakfast sequence has 25 segments, the paper's 10 slices.
inline constexpr std::size_t kMaxPredictionSteps = 64;
// Horizon over which the expected number of remaining steps is summed; the tail left is reported.
inline constexpr std::size_t kMaxCompletionHorizon = 512;
// Subtasks listed in one event (`subtask`, `next`): with the report threshold at 0.05 at most 20 can
// pass it; the most probable 32 are listed whatever the threshold.
inline constexpr std::size_t kMaxReportedSubtasks = 32;
// Bytes of one JSON event line: 64 tasks and 2 x 32 subtasks at about 60 bytes each, with room to spare.
inline constexpr std::size_t kMaxEventBytes = 16384;
// Names of tasks and labels, bytes: long enough for `put_toppingOnTop`, short enough for fixed events.
inline constexpr std::size_t kMaxNameLength = 48;

// --- Sensor frames and the loop (hal/, firmware_like/) ----------------------------------------------------
// The Kinect v1 streams 640x480 depth (11-bit disparity) and 640x480 RGB at 30 Hz (FREENECT_RESOLUTION_MEDIUM);
// every frame buffer is this size, allocated once by the caller at init().
inline constexpr std::size_t kFrameWidth = 640;
inline constexpr std::size_t kFrameHeight = 480;
inline constexpr std::size_t kFramePixels = kFrameWidth * kFrameHeight;
// Joints of a skeleton: the paper's right hand, left hand, right elbow, left elbow and torso.
inline constexpr std::size_t kSkeletonJoints = 5;
// Rows of the loop's stage table: grab, check, record, perception stages of issues 4-6 (segment, track,
// gestures, DBN, correction), events; 16 leaves room for the second Kinect's stages.
inline constexpr std::size_t kMaxStages = 16;
// Timing histograms have 1 us bins up to this bound (a cycle at 30 Hz has 33,333 us); longer samples go
// to the last bin and still set `max` exactly.
inline constexpr std::size_t kTimingHistogramBins = 50000;
// Distinct fault kinds the loop counts (firmware_like/faults.hpp lists them).
inline constexpr std::size_t kMaxFaultKinds = 16;
// Bytes of one fault or HAL error message: a path (up to 256 bytes) and a sentence.
inline constexpr std::size_t kMaxMessageBytes = 512;
// Bytes of a path the HAL opens (recording folder plus file name).
inline constexpr std::size_t kMaxPathBytes = 1024;
// Frames of one recording: 30 minutes at 30 Hz. The replay index is sized to the recording at init().
inline constexpr std::size_t kMaxRecordedFrames = 30 * 60 * 30;

// --- The simulated kitchen (hal/fake/) ---------------------------------------------------------------------
// Objects on the table: the paper's 10, with room for distractors in own scenarios.
inline constexpr std::size_t kMaxSceneObjects = 16;
// Gestures of one scenario script: the paper's longest task has 9 subtasks, each with a point before it,
// plus start/stop and rests: 64 covers three tasks in a row.
inline constexpr std::size_t kMaxScriptGestures = 128;
// Injected faults of one scenario (tests of the fault handling).
inline constexpr std::size_t kMaxInjectedFaults = 32;
// Standard-normal samples of the simulator's noise table: enough that a 640-pixel row draws no
// repeating pattern, small enough to stay in L2 (32 KiB of floats).
inline constexpr std::size_t kNoiseTableSize = 8192;

}  // namespace taskrec::capacity

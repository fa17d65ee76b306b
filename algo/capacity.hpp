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

}  // namespace taskrec::capacity

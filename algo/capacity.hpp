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
// Pair contexts of the second-order subtask chain (dbn/contexts.hpp): the pairs of subtasks that training
// showed followed by a step, the start of a sequence included. Learned from a whole corpus: Breakfast 201,
// EGTEA Gaze+ 6,788, EPIC-KITCHENS-100 31,377; the filter's buffers are (|S| + pairs)·|T| values, sized to
// the loaded model.
inline constexpr std::size_t kMaxPairContexts = std::size_t{1} << 16;
// Listed order-2 successors summed over all pair contexts: 8 per pair context at the bound (EPIC-KITCHENS-100
// has 53,529).
inline constexpr std::size_t kMaxContextEntries = 8 * kMaxPairContexts;
// Entries of a dense table: |T|·|S|² for subtask transitions. 16 Mi doubles = 128 MiB; past that a
// model must use sparse storage (|T| = 64, |S| = 2048 dense would need 2 GiB).
inline constexpr std::size_t kMaxDenseEntries = std::size_t{16} << 20;
// States |T|·|S| from which a sparse model's filter step runs in single precision (precision `auto`,
// dbn::preferred_precision()). Measured (docs/benchmarks.md): at |T| = 16, |S| = 2048 (32,768 states, the
// double prediction 256 KiB) single is already faster, at |T| = 64, |S| = 2048 it is what brings the step
// under 500 us; at |T| = 3, |S| = 2048 (6,144 states) it gains nothing. Below the bound the step keeps
// double precision, the precision the brute-force tests hold to 1e-12, so the paper's model is unchanged.
inline constexpr std::size_t kSinglePrecisionStates = std::size_t{1} << 15;
// States |T|·|S| up to which a double-precision filter step runs as one product with the model's joint
// transition matrix (dbn::JointTable, (|T|·|S|)² doubles) instead of the factored step: at the bound the
// table is 32 KiB and stays in the L1 data cache; past it the product streams the table from L2 and loses
// to the factored step for |T| >= 4 (measured in docs/benchmarks.md). The paper's model has 63 states.
inline constexpr std::size_t kJointTableStates = 64;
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
// Rows of the loop's stage table: grab, check, record, the perception stages (segment, track,
// gestures, DBN, correction), events; 16 leaves room for the second Kinect's stages.
inline constexpr std::size_t kMaxStages = 16;
// Timing histograms have 1 us bins up to this bound (a cycle at 30 Hz has 33,333 us); longer samples go
// to the last bin and still set `max` exactly.
inline constexpr std::size_t kTimingHistogramBins = 50000;
// Distinct fault kinds the loop counts (firmware_like/faults.hpp lists them).
inline constexpr std::size_t kMaxFaultKinds = 24;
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

// --- Gesture recognition (algo/actions/) -------------------------------------------------------------------
// States of one left-to-right gesture HMM: 8 cover a gesture of 1-2 s at 30 Hz (4-8 frames a state);
// 16 leaves room for longer gestures without making the O(states) forward step costly.
inline constexpr std::size_t kMaxHmmStates = 16;
// Features per frame: the 9 motion features of algo/actions/features.hpp (4 parts x 2, plus the torso),
// with room for a second arm pair or extra parts.
inline constexpr std::size_t kMaxFeatureDims = 16;
// Gaussian components of one HMM state's emission: a take reaches near or far objects, a point is made
// with a straight or a bent arm; a few components per state hold such styles, which one Gaussian averages
// into a shape that fits neither. 4 keeps the per-frame cost (components x features per state) small.
inline constexpr std::size_t kMaxMixtures = 4;
// Gesture models of one recogniser: the paper has 8 gestures, MSRC-12 has 12.
inline constexpr std::size_t kMaxGestures = 16;
// States of the threshold (non-gesture) model: every state of every gesture model.
inline constexpr std::size_t kMaxThresholdStates = kMaxGestures * kMaxHmmStates;
// Gaussian components of all those states.
inline constexpr std::size_t kMaxEmissionComponents = kMaxThresholdStates * kMaxMixtures;
// Frames of the sliding window: 4 s at 30 Hz, longer than one execution of any of the paper's gestures
// or of MSRC-12's (a repetition takes about 1 to 3 s).
inline constexpr std::size_t kMaxWindowFrames = 120;
// Frames of the joints' moving average before the features (algo/actions/features.hpp PoseSmoother): 8
// frames are 0.27 s at 30 Hz, longer than that would blur the strokes of a cut (3 in about 1.2 s).
inline constexpr std::size_t kMaxSmoothingFrames = 8;

// --- Objects on the table (algo/objects/) -------------------------------------------------------------------
// Occupied voxels of one frame. A 640x480 Kinect frame at 1 cm voxels fills at most about 180,000 (a wall
// 4 m away: 7.6 mm per pixel, under two pixels per voxel); 2^18 covers that and 5 mm voxels on a table
// scene. Points whose voxel does not fit are counted as dropped, never written past the end.
inline constexpr std::size_t kMaxVoxels = std::size_t{1} << 18;
// Slots of the voxel hash: twice the voxels, so open addressing stays at most half full.
inline constexpr std::size_t kVoxelHashSlots = 2 * kMaxVoxels;
// The organised path's first hash (Segmenter::voxelize_above): 2^15 slots of 4 bytes, 128 KB, for up to
// 16,384 voxels above the table (the milk-carton frame has 5,800); a frame with more is voxelized again
// with the large one.
inline constexpr std::size_t kSmallVoxelHashSlots = std::size_t{1} << 15;
// Points whose voxel keys voxelize() computes ahead of accumulating them: 1024 keys are 8 KB, which stay
// in the L1 cache with the chunk's 12 KB of points. Any size gives the same result.
inline constexpr std::size_t kVoxelChunk = 1024;
// Voxels above the table plane that are clustered: the paper's ten objects at 1 m cover about 10,000 at
// 1 cm; 2^16 leaves room for a chair or a person in the view. Further voxels are counted as dropped.
inline constexpr std::size_t kMaxObjectVoxels = std::size_t{1} << 16;
// Clusters kept per frame, the largest first: the paper's table holds 10 objects; 64 leaves room for clutter.
inline constexpr std::size_t kMaxClusters = 64;
// Points a RANSAC plane hypothesis is scored on (an even subsample of the downsampled cloud): 4096 give the
// inlier fraction to about 1 %, and 256 hypotheses then cost about 1 M point tests.
inline constexpr std::size_t kRansacScoringPoints = 4096;
// Pixels of an organised cloud sampled for its plane (Segmenter::organized_plane): a VGA frame every 9th
// pixel of every 9th row gives 72 x 54 = 3,888, a sample per 2.6 cm of table at 1.5 m, all of them
// scored by RANSAC (kRansacScoringPoints).
inline constexpr std::size_t kMaxPlaneSamples = kRansacScoringPoints;
// Widest organised cloud whose pixel neighbours the organised clustering follows (two rows of voxel
// indices are kept): 1280, SXGA; a wider one is clustered as an unorganised cloud.
inline constexpr std::size_t kMaxImageWidth = 1280;
// Pairs of different voxels of neighbouring pixels in one frame: the milk-carton frame lists about
// 20,000; beyond this the frame is clustered as an unorganised cloud.
inline constexpr std::size_t kMaxImageEdges = std::size_t{1} << 17;
// Upper bound of the configured RANSAC iterations: 1024 find a plane holding 20 % of the points with
// probability 1 - (1 - 0.2^3)^1024 > 0.9997.
inline constexpr std::size_t kMaxRansacIterations = 1024;
// Cluster tolerance in voxels (tolerance / voxel size): at most 4, so that the forward neighbourhood of a
// voxel has at most (9^3 - 1) / 2 = 364 cells, in at most 5 x 9 = 45 columns (dx from 0 to 4, dy from -4
// to 4, each with an interval of dz) that the clustering sweeps.
inline constexpr std::size_t kMaxToleranceVoxels = 4;
inline constexpr std::size_t kNeighbourhoodSide = 2 * kMaxToleranceVoxels + 1;
inline constexpr std::size_t kMaxNeighbourColumns = (kMaxToleranceVoxels + 1) * kNeighbourhoodSide;

// --- Depth-only skeleton (algo/body/) -----------------------------------------------------------------------
// Nodes of the subsampled depth graph: a 640x480 frame at the smallest step of 2 pixels (320 x 240); the
// default step of 4 uses 19,200 of them.
inline constexpr std::size_t kMaxBodyGraphNodes = (kFrameWidth / 2) * (kFrameHeight / 2);
// Geodesic extrema per frame: head, two hands and the lower body's ends (Plagemann et al. 2010 use 5); 8
// leaves room for a person cut by the image border.
inline constexpr std::size_t kMaxGeodesicExtrema = 8;
// Frames of each arm's reach history (the geodesic torso-to-hand distances the tracker remembers to tell a
// hand from an object held in it): 10 s at 30 Hz, longer than a take, pour and release together (5 s).
inline constexpr std::size_t kReachHistoryFrames = 300;

// --- Object recognition and tracking (algo/objects/) -------------------------------------------------------
// Object classes of the recogniser's SVM: the paper's 10 objects, with room for 6 more in own kitchens.
inline constexpr std::size_t kMaxObjectClasses = 16;
// Pairwise SVM decision functions: one per pair of classes (one-vs-one).
inline constexpr std::size_t kMaxClassPairs = kMaxObjectClasses * (kMaxObjectClasses - 1) / 2;
// Support vectors of the SVM: the trainer's model keeps 184 of its 1,198 training views (15 %); 4096 holds a
// model of 16 classes x 500 views even at 50 %. A model with more is refused at configure().
inline constexpr std::size_t kMaxSupportVectors = 4096;
// Voxels of one described cluster: the paper's largest object, the 40 x 25 cm board, shows about 1,000 at
// 1 cm; 8192 hold a forearm with the object in it. A larger cluster is not described (kCapacityExceeded).
inline constexpr std::size_t kMaxDescribedVoxels = 8192;
inline constexpr std::size_t kDescriptorHashSlots = 2 * kMaxDescribedVoxels;
// Cells of the descriptor's dense voxel grid (16 bits each, 512 KB): the cluster's bounds in its
// principal-axes frame plus the neighbourhood's reach. The board (42 x 27 x 5 voxels, 46 x 31 x 9 with the
// reach) takes 13,000; a cluster whose bounds do not fit is described through the hash instead.
inline constexpr std::size_t kDescriptorGridCells = std::size_t{1} << 18;
// Particles of the object tracker: the issue asks for at least 200 and the default is 256 (a step took 323 us
// at load average 3.6, about 1.3 us per particle with a 128-point template); 1024 would take about 1.3 ms.
inline constexpr std::size_t kMaxParticles = 1024;
// Template points of the tracked object (its downsampled points at the last recognition, evenly thinned):
// 128 cover the boiler's visible side at 1.5 cm spacing.
inline constexpr std::size_t kMaxTemplatePoints = 128;
// Side of the tracker's occupancy grid around the predicted position, voxels: 64 voxels of 1 cm cover the
// largest object (the 40 cm board) plus 12 cm of motion either side in one frame.
inline constexpr std::size_t kTrackerGridSide = 64;

}  // namespace taskrec::capacity

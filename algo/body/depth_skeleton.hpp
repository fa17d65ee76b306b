#pragma once
// Upper-body joints from depth alone, for the libfreenect backend, which has no skeleton.
//
// Per frame (docs/depth_skeleton.md):
//  1. A graph of subsampled pixels: one node per `step` x `step` block, at its 3-D point; 8-neighbours joined
//     when their 3-D distance is below `max_edge_m` (Plagemann et al. 2010, Baak et al. 2011).
//  2. Foreground: nodes inside the depth band and, when a background was learned (the empty scene), nearer
//     than it by `background_margin_m`. In the kitchen the table and the objects are nearer the camera than
//     the person, so the nearest body alone would be the table: the background is what separates them.
//  3. The person: the connected foreground component of largest metric area whose size is a person's.
//  4. The torso: the middle of the trunk, the widest part of the person (a distance transform from the
//     silhouette and the depth edges), pushed `torso_depth_m` behind the surface.
//  5. Geodesic extrema (AGEX): Dijkstra from the torso; the farthest node is an extremum, added as a source;
//     again, up to `extrema` times. The head is the extremum above the torso; the two geodesically farthest
//     of the others are the hands; the elbows lie on the hands' geodesic paths at `forearm_m` from the hand.
//     An extremum beyond its arm's learned reach (a percentile of its recent geodesic distances) is an object
//     held: the hand is where the path is at the reach.
//  6. Left and right by the roots' sides, by the previous frame's hands when the roots are close; a hand
//     reaching across the body (its extremum in front of the trunk, rooted below it) is the hand of the side
//     without one. Each hand tracked: a measurement far from its prediction gives way to the extremum near
//     the prediction; a hand hidden behind the other arm across the body keeps its last estimate (confidence
//     0.5). Exponential smoothing over time.
//
// configure() allocates every array for its grid; learn_background() and track() never allocate, never
// throw, read no file or clock. A frame without a person gives a status and an untracked skeleton, never
// invented joints.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/geometry/skeleton.hpp"

namespace taskrec::body {

struct DepthSkeletonConfig {
  // Pinhole intrinsics of the camera the depth image is in (registered to the colour camera on the Kinect).
  float fx = 525.0f, fy = 525.0f;  // pixels, > 0
  float cx = 319.5f, cy = 239.5f;  // pixels
  std::size_t step = 4;            // pixels per graph node in each direction, [2, 16]; 4 gives 160 x 120 nodes
  float min_depth_m = 0.4f;        // the depth band the person is in, metres; readings outside are background
  float max_depth_m = 4.0f;
  float max_edge_m = 0.06f;        // neighbours are joined below this 3-D distance, metres, (0, 0.5]; must
                                   // exceed sqrt(2) step z / fx at the person's depth (3.3 cm at 4 m, step 4)
  // A small component in front of the person and beside it in the image (a hand held towards the camera,
  // cut from its forearm by the depth jump at the occluding edge) is part of the person, joined by the
  // neighbour pairs nearer than attach_edge_m, [max_edge_m, 0.5].
  float attach_edge_m = 0.5f;
  float max_attach_area_m2 = 0.06f;   // such a component is at most this large (a hand and forearm: 0.03)
  float background_margin_m = 0.06f;  // foreground: nearer than the learned background by this, metres
  float min_person_area_m2 = 0.04f;   // the person's visible area at least, m^2 (an upper body: about 0.2)
  float max_person_extent_m = 2.5f;   // and at most this wide or tall, metres (a wall or floor is larger)
  float torso_plateau = 0.8f;         // the torso: mean of the nodes at least this share of the largest
                                      // distance from the silhouette, (0, 1]
  float torso_depth_m = 0.12f;        // the torso joint behind the visible surface, metres (half a trunk)
  float hand_window_m = 0.07f;        // the hand: mean of the nodes this near its extremum, metres
  float hand_depth_m = 0.03f;         // the hand joint behind the visible surface, metres
  float elbow_depth_m = 0.03f;        // the elbow joint behind the visible surface, metres
  float forearm_m = 0.28f;            // hand to elbow along the geodesic path, metres
  float min_hand_geodesic_m = 0.35f;  // an extremum nearer the torso than this (geodesically) is no hand
  // The arm as a chain along the hand's geodesic path, for an object in the hand (which moves the extremum
  // to the object's far end): the shoulder where the path is shoulder_geodesic_m from the torso, the elbow
  // the first path node upper_arm_m (3-D) from it, the hand the first node forearm_m beyond the elbow. When
  // the extremum lies more than object_slack_m beyond that hand, the chain's hand and elbow are taken.
  float shoulder_geodesic_m = 0.22f;
  float upper_arm_m = 0.30f;          // shoulder to elbow, metres (an adult: 0.28 to 0.33)
  float object_slack_m = 0.05f;       // metres; 0: no chain
  // The arm's reach, learned: per arm the reach_percentile of its extremum's geodesic distance from the torso
  // over the last capacity::kReachHistoryFrames frames (at least 30 frames). An extremum farther out than
  // that by reach_slack_m is an object in the hand; the hand is where its path is at the learned reach.
  // reach_slack_m 0: off.
  float reach_percentile = 0.3f;      // [0, 1]
  float reach_slack_m = 0.06f;        // metres
  float head_max_geodesic_m = 0.75f;  // the head is at most this far from the torso, metres
  // An extremum's root: where its path to the torso comes within this of the torso, metres (near the
  // shoulder for a hand). A hand's root is beside or above the torso; a root below it near the midline is
  // the lower body (cut by the table or the image), never a hand. The roots' sides tell left from right.
  float root_geodesic_m = 0.25f;
  // A hand reaching across the body: its forearm lies in front of the trunk and touches it, so its extremum's
  // root is below the torso like the lower body's. Such an extremum nearer the camera than the trunk's
  // surface (the torso's plateau, before torso_depth_m) by more than across_front_m is the hand of a side
  // that has no candidate of its own, metres, > 0 (chosen on the four simulated scenarios: 0.04 to 0.12 tried).
  float across_front_m = 0.04f;
  std::size_t extrema = 5;            // geodesic extrema searched per frame, [3, capacity::kMaxGeodesicExtrema]
  float smoothing = 0.7f;             // weight of the new measurement, (0, 1]; 1: no smoothing
  float max_jump_m = 0.35f;           // a joint that moves farther than this in one frame is not smoothed
  // Each hand tracked over time: its position predicted from the last estimate and velocity. A measurement
  // more than twice track_gate_m from the prediction (the hand reaching across the body, where its
  // extremum's root is no longer on its side and an elbow or a shoulder is taken for it) gives way to the
  // geodesic extremum nearest the prediction when that one is within track_gate_m. A hand placed on an
  // object's path (the learned reach, the arm chain) is left alone. Metres, 0: off.
  float track_gate_m = 0.12f;
  bool mirrored = false;              // true: the image is mirrored (the person's right hand on the right)
};

enum class BodyStatus : std::uint8_t {
  kOk = 0,          // a person: the torso is tracked; each hand and elbow has its own confidence
  kNoDepth,         // too few depth readings (a blank or zero frame)
  kNoPerson,        // depth, but no connected body of a person's size
  kInvalidArgument, // null pointer, a size other than the configured one, or track() before configure()
};

constexpr const char* to_string(BodyStatus s) {
  switch (s) {
    case BodyStatus::kOk: return "ok";
    case BodyStatus::kNoDepth: return "no_depth";
    case BodyStatus::kNoPerson: return "no_person";
    case BodyStatus::kInvalidArgument: return "invalid_argument";
  }
  return "unknown";
}

// The paper's five joints in hal::Joint's order (algo/ does not include hal/): right hand, left hand,
// right elbow, left elbow, torso. Metres in the camera frame (x right, y down, z forward).
inline constexpr std::size_t kRightHand = 0, kLeftHand = 1, kRightElbow = 2, kLeftElbow = 3, kTorso = 4;
// A joint's confidence: 1 measured this frame, 0.5 elbow placed without a full forearm of path or hand kept
// while hidden behind the other arm, 0 not found. The project's one skeleton type.
using JointEstimate = taskrec::JointSample;
using Skeleton = taskrec::Skeleton;

// One geodesic extremum of the last frame (for pictures and tests).
struct Extremum {
  float x = 0, y = 0, z = 0;  // metres, the extremum node's point
  float u = 0, v = 0;         // its pixel
  float geodesic_m = 0;       // its geodesic distance from the torso
  float root_dx = 0, root_dy = 0;  // its root (see root_geodesic_m) relative to the torso, metres
  enum Role : std::uint8_t { kOther = 0, kHead, kHandCandidate } role = kOther;
};

struct TrackCounts {
  std::size_t valid_nodes = 0;       // nodes with a reading in the band
  std::size_t foreground_nodes = 0;  // of which foreground
  std::size_t components = 0;
  std::size_t person_nodes = 0;
  float person_area_m2 = 0;
  std::size_t extrema = 0;
  std::size_t hand_candidates = 0;
  bool head = false;
};

class DepthSkeleton {
 public:
  // Sizes the graph for width x height frames and allocates every array. kInvalidArgument for a setting out
  // of its range or a grid above capacity::kMaxBodyGraphNodes. The only call that allocates.
  BodyStatus configure(const DepthSkeletonConfig& config, std::size_t width, std::size_t height);
  // Adds a frame of the empty scene to the background (per node the nearest reading seen); call it on a few
  // frames before the person enters. Without it, every reading in the band is foreground.
  BodyStatus learn_background(const std::uint16_t* depth_mm, std::size_t width, std::size_t height);
  void clear_background();
  bool has_background() const { return background_frames_ > 0; }
  // Forgets the previous frame's joints (a new person, a cut in the stream).
  void reset();

  // One frame of depth in millimetres (0: no reading). Writes `out` on every call: on anything but kOk,
  // tracked = false and every confidence 0.
  BodyStatus track(const std::uint16_t* depth_mm, std::size_t width, std::size_t height, Skeleton& out);

  const TrackCounts& counts() const { return counts_; }
  std::size_t extremum_count() const { return extremum_count_; }
  const Extremum& extremum(std::size_t k) const { return extrema_[k]; }
  // Per node of the last frame: 1 the person, 0 not (for pictures); grid_width() x grid_height() nodes.
  bool person_node(std::size_t node) const { return person_label_ != 0 && person_[node] != 0; }
  std::size_t grid_width() const { return gw_; }
  std::size_t grid_height() const { return gh_; }
  const DepthSkeletonConfig& config() const { return config_; }
  // The pixel a camera-frame point projects to.
  void project(float x, float y, float z, float& u, float& v) const;

 private:
  void build_nodes(const std::uint16_t* depth_mm);
  bool find_person();
  void find_torso(Vec3& t);
  std::uint32_t nearest_node(const Vec3& p) const;
  void dijkstra(std::uint32_t source, float* dist, std::int32_t* pred);
  void find_extrema(std::uint32_t torso_node);
  void hand_centre(std::uint32_t node, Vec3& out, bool inside) const;
  bool arm_chain(std::uint32_t tip, std::uint32_t& hand, std::uint32_t& elbow);
  float learned_reach(std::size_t side);
  void remember_reach(std::size_t side, float geodesic_m);
  bool joined(std::uint32_t n, std::uint32_t m, float d2) const;
  float elbow_on_path(std::uint32_t hand_node, const Vec3& hand, Vec3& out) const;
  void behind(Vec3& p, float depth_m) const;
  std::uint32_t root_of(std::uint32_t node) const;
  void classify_roots(const Vec3& torso);
  void assign_and_smooth(const Vec3 hand[2], const float root_x[2], const bool found[2], const Vec3 elbow[2],
                         const float elbow_conf[2], const std::uint32_t tip[2], const bool trackable[2], const bool across[2], const Vec3& torso,
                         Skeleton& out);
  bool track_hand(std::size_t side, const Vec3& predicted, const Vec3* other_hand, std::uint32_t other_tip,
                  Vec3& hand, Vec3& elbow, float& elbow_conf, std::uint32_t& tip) const;
  void heap_push_or_decrease(std::uint32_t node, const float* dist);
  std::uint32_t heap_pop(const float* dist);

  DepthSkeletonConfig config_;
  std::size_t width_ = 0, height_ = 0, gw_ = 0, gh_ = 0, nodes_ = 0;
  bool configured_ = false;
  std::size_t background_frames_ = 0;
  // Per node (configure() sizes them).
  std::vector<float> xyz_;            // 3 per node, metres; z = 0 no reading
  std::vector<float> background_z_;   // nearest reading of the empty scene, 0 none
  std::vector<std::uint8_t> foreground_;
  std::vector<std::uint32_t> label_;  // connected component, 0 none
  std::vector<float> component_area_;    // per component label, m^2
  std::vector<std::uint8_t> attach_;     // per component label: joined to the person
  std::vector<std::uint8_t> person_;     // per node: the person's component or one attached to it
  std::vector<std::uint8_t> seam_;       // per node: a person node within kSeamRadius of another component's
  std::vector<std::uint32_t> queue_;  // BFS queue, then the person's node list
  std::vector<float> geo_torso_;      // geodesic distance from the torso
  std::vector<std::int32_t> pred_;    // the torso tree's predecessor, -1 at the root
  std::vector<float> geo_multi_;      // distance from the torso and the extrema found so far (AGEX)
  std::vector<std::uint32_t> heap_;   // indexed binary min-heap of nodes
  std::vector<std::int32_t> heap_pos_;  // a node's slot in heap_, -1 not in it
  std::vector<std::uint32_t> path_;     // one hand's path, from the extremum to the torso
  // Per node: its root's place relative to the torso (classify_roots()).
  static constexpr std::uint8_t kRootUnknown = 0, kRootImageLeft = 1, kRootImageRight = 2, kRootAbove = 3,
                                kRootBelow = 4;
  std::vector<std::uint8_t> root_class_;
  std::size_t heap_size_ = 0;
  std::uint32_t person_label_ = 0;
  std::size_t person_count_ = 0;
  std::array<Extremum, capacity::kMaxGeodesicExtrema> extrema_{};
  std::array<std::uint32_t, capacity::kMaxGeodesicExtrema> extremum_node_{};
  std::size_t extremum_count_ = 0;
  TrackCounts counts_;
  Skeleton previous_;
  bool have_previous_ = false;
  // Frames since each hand (right, left) was last measured; its last position stays in previous_ for the
  // left/right assignment while this is below kHandMemoryFrames.
  std::array<std::uint32_t, 2> unseen_{};
  // Each hand's last velocity (right, left), metres per frame, for the prediction (see track_gate_m).
  std::array<Vec3, 2> velocity_{};
  // Frames each hand has been kept at its last estimate, hidden behind the other arm across the body.
  std::array<std::uint32_t, 2> hidden_{};
  // Each arm's recent reaches (ring buffers) and a scratch copy for the percentile.
  std::array<std::array<float, capacity::kReachHistoryFrames>, 2> reach_{};
  std::array<std::size_t, 2> reach_count_{}, reach_next_{};
  std::array<float, capacity::kReachHistoryFrames> reach_scratch_{};
  static constexpr std::uint32_t kHandMemoryFrames = 15;  // half a second at 30 Hz
  // A hand hidden behind the other arm across the body is kept this long (3 s at 30 Hz; the simulated reaches
  // across last 1 to 1.5 s; 30 and 90 frames gave the same figures on the four scenarios).
  static constexpr std::uint32_t kHiddenFrames = 90;
};

}  // namespace taskrec::body

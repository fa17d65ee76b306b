#pragma once
// The right hand in Algorithm 1: its recent history (a ring of frames), the rest detector, the grasp (which
// scene object a take takes, at the arm's farthest stretch) and the object the hand holds, as one state
// machine. Camera frame, metres, frame numbers of the camera. No HAL, no files, no allocation.
#include <cstddef>
#include <cstdint>

#include "algo/geometry/skeleton.hpp"
#include "algo/geometry/vec3.hpp"
#include "algo/scene/scene.hpp"
#include "algo/static_vector.hpp"

namespace taskrec::hand {

// --- the history ------------------------------------------------------------------------------------------

// Frames of the hand kept: longer than any gesture and its report delay (8.5 s at 30 Hz).
inline constexpr std::size_t kHistoryFrames = 256;

struct HandSample {
  bool ok = false;        // the hand was seen
  bool u_ok = false;      // the forearm's direction is known (elbow seen, forearm longer than 5 cm)
  bool torso_ok = false;  // the torso was seen with the hand
  Vec3 p;                 // the hand
  Vec3 u;                 // the unit forearm direction, elbow to hand
  Vec3 torso;
  bool object_ok = false;  // the tracked object's position at this frame (set by the tracker)
  Vec3 object;
};
using History = Ring<HandSample, kHistoryFrames>;

// The hand as last seen: `ok` for this frame; `p` is kept from the last frame it was seen.
struct HandNow {
  bool ok = false;
  Vec3 p;
};

// Records frame `frame` of the skeleton (a missing skeleton records a frame without a hand) and updates `now`.
HandSample& record(History& history, std::uint64_t frame, const Skeleton& skeleton, bool skeleton_ok, HandNow& now);

// --- the rest detector ------------------------------------------------------------------------------------

// The hand rests once it has stayed within kStillRadius of where it is for kRestFrames frames (half a
// second; the Kinect's joint noise is about 2 cm).
inline constexpr std::uint32_t kRestFrames = 15;
inline constexpr float kStillRadius = 0.04f;

class RestDetector {
 public:
  // The frame `frame` (already recorded in `history`): whether the hand stayed still up to it.
  bool update(const History& history, std::uint64_t frame, const HandNow& now);
  bool resting() const { return frames_ >= kRestFrames; }

 private:
  std::uint32_t frames_ = 0;
};

// --- the grasp --------------------------------------------------------------------------------------------

// The frame of [from, to] with the hand farthest from the torso (the arm's farthest stretch: where a take
// grasps and a release puts down); false when no frame has both.
bool farthest_stretch(const History& history, std::uint64_t from, std::uint64_t to, std::uint64_t& at);

// How far `p` is from a hand at `a` reaching along the unit vector `u` for `length` metres: its distance to
// that segment plus half the way along it (of two objects in line, the nearer one is reached).
float reach_cost(Vec3 p, Vec3 a, Vec3 u, float length);

// The scene object a take of frames [from, to] takes: around the arm's farthest stretch (from 0.2 s before
// to 0.5 s after: the hand stretches out over the object, then down to it), the object whose top comes
// nearest to the hand's reach (`reach_m` along the forearm), within `radius`. -1 none; `at` the frame.
long reached_object(const History& history, const scene::Scene& scene, std::uint64_t from, std::uint64_t to,
                    float radius, float reach_m, std::uint64_t& at);

// --- the object held --------------------------------------------------------------------------------------

// What the hand holds from a take to its release, as the DBN corrected it (the paper's feedback), whether or
// not the tracker follows it, and the check of a resting hand for a release the spotter missed: the hand
// rests while full, the table is segmented once more, and the held object found there at a new place means
// it was put down.
class HeldObject {
 public:
  enum class State : std::uint8_t {
    kFree,          // nothing held by label
    kHeld,          // the take's object, by its corrected label
    kRestAsked,     // the full hand rests: a segmentation of the table is asked for
    kRestChecking,  // the segmentation under way answers the check
    kPutDownSeen,   // the check found the object on the table: its release is to be inferred
    kRestChecked,   // answered, nothing found: no new check before the hand moves
  };
  State state() const { return state_; }
  bool holding() const { return state_ != State::kFree; }
  const scene::ObjectRow& row() const { return row_; }

  // A take: a new hold begins, nothing known of it yet; any check of the last one is dropped.
  void take() { state_ = State::kFree; }
  // The DBN corrected the observation of the take or of a use of the held object: the hand holds that.
  void hold(const scene::ObjectRow& corrected);
  // A release (observed or inferred): the hand is free.
  void release() { state_ = State::kFree; }
  // The hand rests while full (`full`: held, or followed by the tracker with `followed` its object's
  // probabilities) and nothing may still report on these frames: true when a segmentation is to be asked.
  bool rest(bool full, const scene::ObjectRow& followed);
  // The hand moved: its next rest may be checked again.
  void moved();
  // A segmentation starts: true when it answers the check asked for.
  bool segmentation_started();
  bool checking() const { return state_ == State::kRestChecking; }
  // The segmentation answered the check: the object found put down at `at`, or not.
  void answered(bool found, Vec3 at);
  // A put-down seen and not yet observed: true once, with where.
  bool take_put_down(Vec3& at);

 private:
  State state_ = State::kFree;
  scene::ObjectRow row_{};
  Vec3 put_down_;
};

}  // namespace taskrec::hand

#pragma once
// The table scene of Algorithm 1 across segmentations: the objects standing on the table as the last
// segmentation and recognition saw them, which clusters are the person (not objects), the permanence of an
// object the person hides, and the place where a carried object was put down. Camera frame, metres; labels
// are indices into the task model's objects (-1 unknown). No HAL, no files, no allocation.
#include <array>
#include <cstddef>
#include <cstdint>

#include "algo/capacity.hpp"
#include "algo/geometry/skeleton.hpp"
#include "algo/geometry/vec3.hpp"
#include "algo/objects/segmenter.hpp"
#include "algo/static_vector.hpp"

namespace taskrec::scene {

// Class probabilities over the task model's objects.
using ObjectRow = std::array<double, capacity::kMaxObjects>;

struct SceneObject {
  Vec3 centroid;  // the recogniser's estimate of the object's centre
  Vec3 top;       // the centre of its top surface: where a hand takes it
  Vec3 min, max;  // the cluster's box
  std::uint32_t points = 0;
  long label = -1;
  float p = 0;
  bool unknown = false;  // the recogniser found it none of its classes: its evidence is uniform
};

// One object of the scene: where it is, what it is, and its shape (points relative to the centre, for
// starting the tracker on it).
struct TableObject {
  SceneObject object;
  ObjectRow p{};
  StaticVector<Vec3, capacity::kMaxTemplatePoints> shape;
};

using Scene = StaticVector<TableObject, capacity::kMaxClusters>;

// The boxes of the clusters that are the person.
struct Box {
  Vec3 min, max;
};
using PersonBoxes = StaticVector<Box, capacity::kMaxClusters>;

// --- which clusters are the person -----------------------------------------------------------------------

// A cluster is the person when its box (`kBoneMargin` wider) holds a joint or is crossed by a bone of the
// arms (torso-elbow, elbow-hand), or when one of its points lies within kTrunkRadius of the trunk below the
// torso joint (down along the table's normal, at most kTrunkDrop). `skeleton` must be tracked.
inline constexpr float kBoneMargin = 0.05f;
inline constexpr float kTrunkRadius = 0.17f;  // a torso's half depth (14 cm in the simulator) plus 3 cm
inline constexpr float kTrunkDrop = 0.30f;    // the torso joint is about 25 cm above the hips
bool is_person(const objects::Cluster& cluster, const float* points, std::size_t n, const objects::Plane& plane,
               const Skeleton& skeleton);

// Whether the segment from `a` to `b` passes through the box [lo - margin, hi + margin].
bool segment_hits_box(Vec3 a, Vec3 b, Vec3 lo, Vec3 hi, float margin);
// The distance from `p` to the segment from `a` along the unit vector `u` for `length` metres.
float segment_distance(Vec3 p, Vec3 a, Vec3 u, float length);

// --- a recognised cluster as a scene object --------------------------------------------------------------

// An object's lowest point is within this of the table plane, m: the plane distance (1 cm) and a voxel
// (1 cm) of margin, plus the sensor's noise at 1.5 m. Higher, the cluster floats: a piece of an arm.
inline constexpr float kMaxStandingGap = 0.04f;
bool stands_on_table(const float* points, std::size_t n, const objects::Plane& plane);
// The centre of the points within 2 cm of the highest above the table (`centroid` for no points).
Vec3 top_of(const float* points, std::size_t n, const objects::Plane& plane, Vec3 centroid);
// The points relative to `centroid`, thinned evenly to the shape's capacity.
void shape_of(const float* points, std::size_t n, Vec3 centroid,
              StaticVector<Vec3, capacity::kMaxTemplatePoints>& shape);

// --- object permanence -----------------------------------------------------------------------------------

// An object of the scene `before` that `next` lacks (none within kSameObject of its centre) and that lies
// inside a box of the person (a hand reaching for it joined it to the arm) is still there: it is added to
// `next`. `carried` (an index into `before`, -1 none) is in the hand, not on the table. Returns the objects
// kept; false in `fits` when `next` had no room for one.
inline constexpr float kSameObject = 0.06f;
std::size_t keep_hidden(const Scene& before, long carried, const PersonBoxes& person, Scene& next, bool& fits);

// --- the put-down place ----------------------------------------------------------------------------------

// The held object is on the table again when `next` has an object of its class (`label`), at least
// kPutDownProbability sure, kPutDownFromHand from the hand (when known) and kPutDownNew from every object of
// `before` but the carried one (a new place, not one already taken). The first such object's centre.
inline constexpr double kPutDownProbability = 0.8;
inline constexpr float kPutDownFromHand = 0.15f;
inline constexpr float kPutDownNew = 0.06f;
bool find_put_down(const Scene& next, const Scene& before, long carried, long label, const Vec3* hand, Vec3& at);

// The most probable of the first `n` entries and its probability; -1 when none is above 0.
long argmax(const double* v, std::size_t n, double& best);

}  // namespace taskrec::scene

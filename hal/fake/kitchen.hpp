#pragma once
// The simulated kitchen: the paper's ten objects with the sizes and colours of the real things, the table,
// the person's body dimensions and the camera pose. A scenario (scenario.hpp) says what the person does.
#include <array>
#include <cmath>
#include <cstddef>

#include "algo/capacity.hpp"
#include "hal/common/camera_pose.hpp"
#include "hal/fake/geometry.hpp"

namespace taskrec::hal::sim {

struct ObjectSpec {
  const char* name;     // as in config/kitchen.yaml
  ShapeKind kind;
  Vec3 half;            // metres: box half sizes; ellipsoid radii; cylinder (r, r, half height)
  std::uint8_t rgb[3];
  float home_x, home_y;  // default place on the table, world metres
};

// The paper's object dataset (Fig. 4b), sized as the common real items: a 40 x 25 cm board, a 8 cm apple,
// a 22 cm knife 2.5 cm wide, a 9.5 cm mug, a 1.7 l kettle, 1 kg sugar box, tea / coffee boxes, a 1 l carton.
inline constexpr std::size_t kKitchenObjects = 10;
extern const std::array<ObjectSpec, kKitchenObjects> kObjects;

// World frame: x to the camera's right, y away from the camera, z up; metres.
struct KitchenLayout {
  float table_top_z = 0.90f;                       // a kitchen counter
  float table_x0 = -0.65f, table_x1 = 0.65f;       // table extent
  float table_y0 = 0.95f, table_y1 = 1.55f;
  float table_thickness = 0.04f;
  float wall_y = 3.2f;                             // the back wall
  float person_y = 1.72f;                          // the person stands behind the table, facing the camera
  Vec3 camera{0.0f, 0.0f, 1.45f};                  // the Kinect, on a tripod in front of the table
  float camera_pitch_rad = 0.30f;                  // about 17 degrees down: the table and the whole person
  float camera_yaw_rad = 0.0f;                     // about z from +y (0: looking along +y, at the person)
};

// The camera's axes (hal/common/camera_pose.hpp).
using hal::camera_axes;

// The person: capsules and spheres, sizes of an adult of 1.75 m.
struct BodySpec {
  float shoulder_half_width = 0.19f;
  float shoulder_z = 1.40f;
  float hip_z = 0.95f;
  float torso_radius = 0.14f;
  float head_radius = 0.10f;
  float upper_arm = 0.30f, forearm = 0.28f;  // shoulder-elbow, elbow-hand centre
  float arm_radius = 0.045f, hand_radius = 0.045f;
  // Style (simulated users, tools/actions/sim_users.hpp): scales the cutting strokes, the start wave and how
  // far the point and stop gestures reach out from the rest pose; 1 is the default person, [0.5, 1.5].
  float gesture_amplitude = 1.0f;
};

// Where object `k` rests on the table: its default place, standing on the top.
inline Vec3 object_home(std::size_t k, const KitchenLayout& layout) {
  return {kObjects[k].home_x, kObjects[k].home_y, layout.table_top_z + kObjects[k].half.z};
}

}  // namespace taskrec::hal::sim

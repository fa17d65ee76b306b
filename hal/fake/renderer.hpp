#pragma once
// Renders the kitchen as a Kinect sees it, at 640x480 from the colour camera's intrinsics. What does not
// move is rendered once at init(): the room (floor, wall, table) with the objects at home, in one version
// for each object that may be in the hand (that one left out). Per frame: that background, the object in
// the hand and the person's capsules over it (each shape only inside its projected box), then the sensor
// model: edge dropouts, depth noise
// sigma = a + b z^2, and quantisation to 11-bit disparity through the Kinect's curve. No allocation in
// render(); deterministic for a seed and frame number.
#include <array>
#include <cstdint>
#include <vector>

#include "algo/capacity.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/fake/choreography.hpp"
#include "hal/frame.hpp"

namespace taskrec::hal::sim {

class Renderer {
 public:
  void init(const KinectModel& model, const KitchenLayout& layout, const BodySpec& body, const Scenario& scenario);
  // Writes disparity, depth_mm and rgb of `frame`; returns the out-of-range count of the conversion.
  std::uint32_t render(const Pose& pose, std::uint64_t frame, RgbdFrame& out);
  // World -> colour camera frame (x right, y down, z forward), metres.
  Vec3 to_camera(Vec3 world) const;
  // For each object of the last render() that is not in the hand (`held`) and not hard to see: how many
  // pixels show it and the one nearest the middle of those (GroundTruth's view fields); the others 0.
  void object_views(int held, GroundTruth& truth) const;

 private:
  void draw(const Shape& s, std::uint8_t* rgb);
  void draw_object(const Pose& pose, std::size_t k, std::uint8_t* rgb);
  void shade(const Shape& s, Vec3 normal, std::size_t pixel, std::uint8_t* rgb) const;

  KinectModel model_;
  DisparityTable table_;
  KitchenLayout layout_;
  BodySpec body_;
  const Scenario* scenario_ = nullptr;
  Vec3 cx_, cy_, cz_;           // camera axes in the world
  std::vector<Vec3> ray_;       // per pixel, world direction with unit optical-axis component
  std::vector<float> inv_ray_length_;
  // Backgrounds: version h + 1 has every object at home but object h (version 0: all of them).
  std::vector<float> bg_z_, z_;
  std::vector<std::uint8_t> bg_rgb_;
  // Which object each pixel shows (kNoObject: the room or the person): for the hard-to-see objects'
  // dropouts and the labelled views of a recording.
  static constexpr std::uint8_t kNoObject = 255;
  std::vector<std::uint8_t> bg_id_, id_;
  struct Box { std::size_t u0 = 0, v0 = 0, u1 = 0, v1 = 0; };  // inclusive; u1 < u0: not in view
  std::array<Box, kKitchenObjects> home_box_{};               // each object's pixels at home
  std::uint8_t drawing_ = kNoObject;  // the id draw() writes
  bool any_hard_to_see_ = false;
  std::array<float, capacity::kNoiseTableSize> gauss_{};
  Vec3 light_;
};

}  // namespace taskrec::hal::sim

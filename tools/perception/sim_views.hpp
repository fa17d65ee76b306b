#pragma once
// Simulated views of the kitchen's objects for training and testing the recogniser: the simulator's
// renderer (hal/fake/renderer.hpp: the same room, camera model, Kinect noise and disparity quantisation as
// the runtime's simulated frames) with one object moved to a random free place on the table at a random
// yaw, the person out of view, the other objects at home. Each view is segmented and the cluster nearest
// the object's true centre is described. Tool code: allocates freely.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algo/objects/descriptor.hpp"
#include "algo/objects/recognizer.hpp"
#include "algo/objects/segmenter.hpp"
#include "hal/fake/renderer.hpp"
#include "hal/fake/scenario.hpp"

namespace taskrec::tools {

// The segmentation settings of the recogniser's views: the default 1 cm / 1 cm / 2 cm, clusters of at least
// 20 voxels (the knife shows 30-50), and a crop to the table's region so that the plane is the table.
objects::SegmenterConfig table_segmenter_config();

struct ObjectView {
  int object = -1;           // kObjects index
  bool found = false;        // a cluster within 12 cm of the object's centre
  std::uint32_t points = 0;  // its downsampled points
  float descriptor[objects::kDescriptorLength] = {};
  float centre[3] = {0, 0, 0};       // true centre, camera frame
  float forward = 0, up = 0;         // true centre minus the visible centroid, along the ray's horizontal
                                     // direction and the plane normal (for the tracker's centre offsets)
};

class ViewGenerator {
 public:
  // `layouts` camera placements (1-3), noise seed `seed`.
  ViewGenerator(int layouts, std::uint64_t seed);
  ~ViewGenerator();
  // A random view of object k: its place, yaw, camera layout and noise drawn from `rng` state.
  ObjectView render(int k, std::uint64_t& rng);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace taskrec::tools

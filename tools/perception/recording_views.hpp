#pragma once
// Object views from labelled recordings (objects.txt beside the frames, docs/hal.md): each labelled frame
// is replayed and segmented as the loop's objects stage does it (the runtime configuration's perception
// settings), and the cluster under each label is described. Tool code: allocates and throws.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algo/objects/descriptor.hpp"
#include "firmware_like/io/runtime_config.hpp"

namespace taskrec::tools {

struct LabelledView {
  std::string label;
  std::string where;        // "DIR/objects.txt:LINE", for messages
  std::string recording;    // the recording's folder
  std::uint64_t frame = 0;
  std::uint32_t points = 0;  // the cluster's downsampled points
  float descriptor[objects::kDescriptorLength] = {};
};

// How far a labelled point may lie from its cluster's nearest downsampled point: a pixel's own point is
// within a voxel of it; a point given in metres may be the object's centre, inside it.
inline constexpr float kPixelReach = 0.03f;
inline constexpr float kPointReach = 0.10f;
// A labelled pixel without a depth reading takes the nearest pixel with one within this many pixels.
inline constexpr int kPixelSearch = 4;

// Every view of every recording in `dirs`, in the order of the folders and of their objects.txt lines.
// Throws std::runtime_error with one line naming the file (and line): a folder that is not a recording, a
// recording without objects.txt or with no view in it, a bad label (read_labels()), a frame that does not
// replay, a label on no cluster.
std::vector<LabelledView> views_from_recordings(const std::vector<std::string>& dirs,
                                                const io::RuntimeConfig& config);

}  // namespace taskrec::tools

#pragma once
// The owner's labels of a recording, two plain text files beside its frames (docs/hal.md):
//   labels.txt   `task NAME` once, then one line per gesture segment, in time order:
//                `first_frame last_frame gesture object` (object `-`: the gesture acts on none)
//   objects.txt  one line per labelled object view: `frame u v label` (a colour pixel on the object) or
//                `frame x y z label` (a point on it in the colour camera frame, metres)
// `#` starts a comment line. Frames are the recording's frame numbers (a simulator recording keeps the
// simulator's, a Kinect's count from 0). The simulator writes both files from its truth when it records
// (RecordingWriter); taskrec-label writes them for a Kinect recording; the trainers read them. Both
// writers format their lines through format_segment() and format_*_view(), so a file written either way
// reads back the same.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/ground_truth.hpp"
#include "hal/status.hpp"

namespace taskrec::hal {

struct LabelSegment {
  std::uint64_t first = 0, last = 0;  // inclusive
  Gesture gesture = Gesture::kTake;
  std::string object;  // empty: none
  std::size_t line = 0;  // in labels.txt, for the trainers' messages (0: not read from a file)
};

struct ObjectView {
  std::uint64_t frame = 0;
  bool pixel = true;         // u, v (colour pixel) when true; x, y, z (metres, colour camera frame) when false
  int u = 0, v = 0;
  float x = 0, y = 0, z = 0;
  std::string label;
  std::size_t line = 0;  // in objects.txt
};

struct RecordingLabels {
  std::string task;  // empty when labels.txt is absent
  std::vector<LabelSegment> segments;
  std::vector<ObjectView> views;
  bool has_labels = false, has_views = false;  // whether each file was there
};

// A label, a task or an object name: 1 to kMaxNameLength - 1 bytes of [a-z0-9_], so that it fits the
// runtime's fixed name buffers and reads back as one word.
bool valid_label_name(const std::string& name);

// One line of each file, without the line break; `n` bytes at most (a line of a valid segment or view is
// below 160 bytes). Returns the length written, or 0 when `n` is too small.
std::size_t format_segment(char* out, std::size_t n, std::uint64_t first, std::uint64_t last, Gesture g,
                           const char* object);
std::size_t format_pixel_view(char* out, std::size_t n, std::uint64_t frame, int u, int v, const char* label);
std::size_t format_point_view(char* out, std::size_t n, std::uint64_t frame, float x, float y, float z,
                              const char* label);

// Reads labels.txt and objects.txt of the recording in `dir` (each may be absent) and checks them against
// the recording's frames: `frames` are its frame numbers in increasing order. kOk, or a status with
// `error` naming the file and line: a malformed line, an unknown gesture, a bad name, a segment that ends
// before it starts, overlaps the one before or names a frame past the recording's end, a view of a frame
// the recording does not hold, a pixel outside the 640x480 image, a point that is not finite or not in
// front of the camera, labels.txt without its task line.
HalStatus read_labels(const std::string& dir, const std::vector<std::uint64_t>& frames, RecordingLabels& out,
                      std::string& error);

// Writes labels.txt (when `labels.has_labels`) and objects.txt (when `labels.has_views`) into `dir`,
// replacing them. false with `error` when a file cannot be written or a name is not valid_label_name().
bool write_labels(const std::string& dir, const RecordingLabels& labels, std::string& error);

}  // namespace taskrec::hal

#pragma once
// Writes a session in fakenect's format (so fakenect, the replay backend and libfreenect's own tools can
// read it) plus taskrec's skeleton stream and ground truth. open() creates the folder and allocates;
// write() uses POSIX calls and preallocated buffers only, so it can run inside the loop.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/frame.hpp"
#include "hal/ground_truth.hpp"
#include "hal/status.hpp"

namespace taskrec::hal {

struct RecordingInfo {
  std::string source = "sim";         // sim | kinect
  bool disparity_registered = true;   // the simulator's disparity is in colour pixels already
  std::int64_t frame_period_us = 33333;
  std::vector<std::string> objects;   // the scene's object names (ground-truth indices)
  // A folder that holds a recording (an INDEX.txt) is refused unless this is set; then the frames its
  // INDEX.txt lists are removed first, so that no stale frame of the old recording stays beside the new.
  bool overwrite = false;
  // Labels from the ground truth (docs/hal.md), for recordings that have one (the simulator's):
  // task non-empty writes labels.txt, `task` then one line per gesture segment of the truth;
  // view_every > 0 writes objects.txt, a view of every object that min_view_pixels or more pixels show,
  // on every view_every-th frame. Names must be valid_label_name().
  std::string task;
  std::uint32_t view_every = 0;
  std::uint32_t min_view_pixels = 400;
};

class RecordingWriter {
 public:
  RecordingWriter() = default;
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Creates `dir` (its parent must exist) or reuses an empty one. false with `error`.
  bool open(const std::string& dir, const RecordingInfo& info, std::string& error);
  // One frame: its depth and colour files and INDEX.txt lines; the skeleton and truth lines when given.
  HalStatus write(const RgbdFrame& frame, const Skeleton* skeleton, const GroundTruth* truth);
  // A fault of the stream, in faults.txt, so that a replay reports it as it was live: the camera's at the
  // cycle's time `time_us` (no frame that cycle: a drop, a vanished device), the skeleton's at frame
  // `frame` (none, or kCorrupt: joints that were not finite). `message` is the live message (one line).
  HalStatus write_camera_fault(std::int64_t time_us, HalStatus status, const char* message);
  HalStatus write_skeleton_fault(std::uint64_t frame, HalStatus status, const char* message);
  // Ends the recording (the open gesture segment's line included). false when that line could not be
  // written (last_error()).
  bool close();
  const char* last_error() const { return error_; }
  std::size_t frames_written() const { return frames_; }
  // After a failed open(): true when it refused a folder that holds a recording (not an output error).
  bool refused_existing() const { return refused_existing_; }

 private:
  bool line(int fd, const char* text, std::size_t n);
  std::string dir_;
  HalStatus fault_line(const char* stream, long long key, HalStatus status, const char* message);
  bool label(const GroundTruth& truth, std::uint64_t frame);
  bool end_segment();
  int index_fd_ = -1, skeleton_fd_ = -1, truth_fd_ = -1, faults_fd_ = -1, labels_fd_ = -1, views_fd_ = -1;
  std::vector<std::string> objects_;
  std::uint32_t view_every_ = 0, min_view_pixels_ = 0;
  // The gesture segment being written to labels.txt: frames first..last of one (gesture, object).
  bool segment_open_ = false;
  std::uint64_t segment_first_ = 0, segment_last_ = 0;
  Gesture segment_gesture_ = Gesture::kRest;
  int segment_object_ = -1;
  std::vector<std::uint8_t> depth_file_;
  std::size_t frames_ = 0;
  bool refused_existing_ = false;
  char path_[1024] = {};
  char error_[512] = {};
};

}  // namespace taskrec::hal

#pragma once
// The replay backend: a recording in fakenect's format (from a Kinect, from fakenect's `record`, or from
// the simulator through RecordingWriter) as camera, skeleton source and, for simulator recordings, ground
// truth. open() reads the index and allocates; grab() reads one frame's files into the caller's buffers.
#include <cstdint>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/common/kinect_model.hpp"
#include "hal/ground_truth.hpp"
#include "hal/rgbd_camera.hpp"
#include "hal/skeleton_source.hpp"

namespace taskrec::hal {

class ReplayRecording final : public RgbdCamera, public SkeletonSource, public GroundTruthSource {
 public:
  // `clock` paces the replay: a frame is handed out once the clock has reached its recorded time (so frames
  // missing from the recording are missing again); nullptr hands out one frame per grab(). A frame more
  // than `max_gap_us` ahead of the clock (a time jump in the recording) is handed out at once: the loop
  // resynchronises its clock to it (the same bound, its `time_jump_us`) rather than pacing the gap. 0: no bound.
  ReplayRecording(std::string dir, const KinectModel& model, const Clock* clock, std::int64_t max_gap_us = 0);

  HalStatus open() override;
  HalStatus grab(RgbdFrame& frame) override;
  void close() override {}
  const char* last_error() const override { return error_; }
  const char* name() const override { return "replay"; }

  HalStatus read(std::uint64_t frame, Skeleton& out) override;
  HalStatus truth(std::uint64_t frame, GroundTruth& out) override;
  std::size_t object_count() const override { return objects_.size(); }
  const char* object_name(std::size_t k) const override { return objects_[k].c_str(); }

  std::size_t frames() const { return depth_.size(); }
  // The number grab() gives each frame, in the recording's order (after open(); allocates).
  std::vector<std::uint64_t> frame_numbers() const;
  bool has_skeleton() const { return !skeleton_.empty(); }
  bool has_truth() const { return !truth_.empty(); }
  bool disparity_registered() const { return registered_; }
  const std::string& source() const { return source_; }
  std::int64_t frame_period_us() const { return period_us_; }

 private:
  struct Entry {
    std::string file;
    double time_s = 0;
    std::uint32_t timestamp = 0;
    int rgb = -1;  // for a depth entry: its colour entry
  };
  // A live fault that faults.txt recorded: the camera's at a cycle time, the skeleton's at a frame.
  struct RecordedFault {
    long long key = 0;  // time_us (camera) or frame (skeleton)
    HalStatus status = HalStatus::kNoFrame;
    std::string message;
  };
  HalStatus fail(HalStatus s) { last_ = s; return s; }
  std::uint64_t number_of(std::size_t entry) const;
  HalStatus recorded(const RecordedFault& f);
  bool load_index(std::string& what);
  bool load_meta(std::string& what);
  bool load_skeleton(std::string& what);
  bool load_truth(std::string& what);
  bool load_faults(std::string& what);

  std::string dir_;
  KinectModel model_;
  DisparityTable table_;
  const Clock* clock_;
  std::int64_t max_gap_us_;
  std::vector<Entry> depth_, rgb_;
  std::vector<std::uint8_t> file_;
  std::vector<Skeleton> skeleton_;
  std::vector<GroundTruth> truth_;
  std::vector<RecordedFault> camera_faults_, skeleton_faults_;  // sorted by key
  std::vector<std::string> objects_;
  std::string source_ = "kinect";
  bool registered_ = false;
  std::int64_t period_us_ = 33333;
  std::size_t next_ = 0;
  HalStatus last_ = HalStatus::kOk;
  char path_[1024] = {};
  char error_[512] = {};
};

}  // namespace taskrec::hal

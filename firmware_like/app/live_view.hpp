#pragma once
// The picture for people at the robot (--view, --snapshot DIR): the colour image with the skeleton, the
// clusters with their labels and the tracked object drawn over it, the depth image beside it, and a strip
// below with a bar per task, the predicted next subtask and the last observation. OpenCV, host-side: it is
// not a stage of the loop, the app draws it between cycles, and its allocations are outside the loop's
// zero-allocation count (the runtime counts allocations inside cycles only).
#include <cstdint>
#include <memory>
#include <string>

#include "firmware_like/loop/runtime.hpp"

namespace cv {
class Mat;
}

namespace taskrec::app {

// A build without OpenCV (TASKREC_WITH_OPENCV=OFF, the aarch64 build) links live_view_disabled.cpp instead:
// open() then refuses --view and --snapshot with a message, and update() does nothing.
class LiveView {
 public:
  LiveView();
  ~LiveView();
  // `window`: show it in an OpenCV window (needs a display); `snapshot_dir` non-empty: write
  // view_NNNNNN.png there every `every` frames. false with `error` when the folder cannot be made or there
  // is no display.
  bool open(bool window, const std::string& snapshot_dir, std::uint32_t every, std::string& error);
  // Draws the runtime's last cycle (when it had a frame) and shows or writes it on the frames due.
  // false with `error` when a PNG cannot be written.
  bool update(const loop::Runtime& runtime, std::string& error);
  // The picture of the runtime's last cycle.
  void draw(const loop::Runtime& runtime, cv::Mat& out) const;
  std::size_t written() const { return written_; }
  const std::string& last_path() const { return last_path_; }
  bool active() const { return window_ || !dir_.empty(); }

 private:
  bool window_ = false;
  std::string dir_;
  std::uint32_t every_ = 30;
  std::uint64_t seen_ = 0;
  std::size_t written_ = 0;
  std::string last_path_;
  std::unique_ptr<cv::Mat> canvas_;
};

}  // namespace taskrec::app

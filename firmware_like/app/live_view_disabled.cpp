// The live view in a build without OpenCV (TASKREC_WITH_OPENCV=OFF): nothing to draw with, so --view and
// --snapshot are refused at start-up with a message, and a run without them is unchanged.
#include "firmware_like/app/live_view.hpp"

namespace cv {
class Mat {};
}  // namespace cv

namespace taskrec::app {

LiveView::LiveView() = default;
LiveView::~LiveView() = default;

bool LiveView::open(bool window, const std::string& snapshot_dir, std::uint32_t, std::string& error) {
  if (window || !snapshot_dir.empty()) {
    error = "--view and --snapshot need OpenCV, and this taskrec was built without it (TASKREC_WITH_OPENCV=OFF)";
    return false;
  }
  return true;
}

bool LiveView::update(const loop::Runtime&, std::string&) { return true; }

void LiveView::draw(const loop::Runtime&, cv::Mat&) const {}

}  // namespace taskrec::app

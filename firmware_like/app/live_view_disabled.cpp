// The live view of the binary without OpenCV (taskrec, which the robot runs; every binary of a build with
// TASKREC_WITH_OPENCV=OFF): nothing to draw with, so --view and --snapshot are refused at start-up with a
// message, and a run without them is unchanged.
#include "firmware_like/app/live_view.hpp"

namespace cv {
class Mat {};
}  // namespace cv

namespace taskrec::app {

LiveView::LiveView() = default;
LiveView::~LiveView() = default;

bool LiveView::open(bool window, const std::string& snapshot_dir, std::uint32_t, std::string& error) {
  if (window || !snapshot_dir.empty()) {
    error = "--view and --snapshot are taskrec-view's (the same program with OpenCV's live view): this binary "
            "links no OpenCV (not built at all with TASKREC_WITH_OPENCV=OFF)";
    return false;
  }
  return true;
}

bool LiveView::update(const loop::Runtime&, std::string&) { return true; }

void LiveView::draw(const loop::Runtime&, cv::Mat&) const {}

}  // namespace taskrec::app

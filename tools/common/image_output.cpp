// check_image_output(), apart from the other argument checks because it asks OpenCV's image codecs, which
// only the tools that write images with OpenCV link (their libraries bring GDAL: docs/benchmarks.md).
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>

#include "hal/common/excerpt.hpp"
#include "tools/common/cli_args.hpp"

namespace taskrec::tools {

bool check_image_output(const std::string& path, std::string& error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    error = hal::excerpt(path, 256) + ": is a directory, not an image file to write";
    return false;
  }
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot + 1 == path.size() ||
      !cv::haveImageWriter(path)) {
    error = hal::excerpt(path, 256) + ": not an image file name OpenCV can write (use .png, .jpg, .bmp, .tif, ...)";
    return false;
  }
  return true;
}

}  // namespace taskrec::tools

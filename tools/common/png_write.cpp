// write_png() with libpng rather than OpenCV's imwrite: the plots are drawn with opencv_core and
// opencv_imgproc only, so that the tools that draw them (taskrec-dbn, taskrec-plot) do not load OpenCV's
// image codecs, which on Debian bring GDAL and its dependencies (about 40 MB resident, docs/benchmarks.md).
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>

#include "tools/common/plot.hpp"

namespace taskrec::tools {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// libpng reports a fault by longjmp to the setjmp in write_rows(); this keeps its message for the caller.
void on_png_error(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text) *text = message;
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// The rows of an 8-bit image with 1 (grey), 3 (B, G, R) or 4 (B, G, R, A) channels into `file`. No C++
// object with a destructor lives between setjmp and a longjmp.
bool write_rows(std::FILE* file, const cv::Mat& image, std::string& message) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, on_png_error, on_png_warning);
  if (!png) {
    message = "cannot start libpng";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_init_io(png, file);
  const int channels = image.channels();
  const int type = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), 8, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (channels >= 3) png_set_bgr(png);  // OpenCV's channel order
  for (int y = 0; y < image.rows; ++y) png_write_row(png, image.ptr<png_byte>(y));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool write_png(const std::string& path, const cv::Mat& image, std::string& error) {
  const int channels = image.channels();
  if (image.empty() || image.depth() != CV_8U || !(channels == 1 || channels == 3 || channels == 4)) {
    error = path + ": cannot write the image (not 8-bit grey, BGR or BGRA)";
    return false;
  }
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) {
    error = path + ": cannot open for writing";
    return false;
  }
  std::string message;
  const bool rows = write_rows(file.get(), image, message);
  const bool closed = std::fclose(file.release()) == 0;
  if (!rows || !closed) {
    error = path + ": cannot write the image" + (message.empty() ? std::string() : " (" + message + ")");
    return false;
  }
  return true;
}

}  // namespace taskrec::tools

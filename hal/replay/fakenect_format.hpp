#pragma once
// libfreenect's `record` format, which fakenect replays: a folder with INDEX.txt listing one file a line,
//   d-<time>-<timestamp>.pgm   "P5 640 480 65535\n" + 640x480 uint16 11-bit disparity, little-endian (host
//                              order, as `record` writes it on x86; not the big-endian order of the PGM spec)
//   r-<time>-<timestamp>.ppm   "P6 640 480 255\n" + 640x480 RGB8
//   a-<time>-<timestamp>.dump  accelerometer state (skipped here)
// <time> is seconds (%f) of the recording's clock, <timestamp> the device's 32-bit counter.
// taskrec adds three text files beside them, which fakenect ignores (docs/hal.md documents them):
//   taskrec.txt   `key value` lines: source, disparity_registered, frame_period_us
//   skeleton.txt  one line a frame: frame time_us tracked, then x y z confidence of the five joints
//   truth.txt     one line a frame of the simulator's ground truth
// Parsing and formatting only; no allocation.
#include <cstddef>
#include <cstdint>

#include "hal/frame.hpp"
#include "hal/status.hpp"

namespace taskrec::hal::fakenect {

inline constexpr std::size_t kDepthBytes = kPixels * 2;
inline constexpr std::size_t kRgbBytes = kPixels * 3;
// A header is one line; 64 bytes is more than "P5 640 480 65535\n".
inline constexpr std::size_t kMaxHeaderBytes = 64;

struct IndexEntry {
  char type = 0;           // 'd', 'r' or 'a'
  double time_s = 0;       // the recording's clock
  std::uint32_t timestamp = 0;
};

// Parses one INDEX.txt line ("d-1.000000-12345.pgm"). false: not of that form.
bool parse_index_line(const char* line, std::size_t length, IndexEntry& out);
// Writes the file name of an entry into `out` (at least 64 bytes): "d-%f-%u.pgm".
void format_file_name(char type, double time_s, std::uint32_t timestamp, char* out, std::size_t capacity);

// Parses a PGM/PPM header "P5 640 480 65535\n"; `offset` is where the data starts. false with `error`.
bool parse_header(const std::uint8_t* data, std::size_t size, const char* magic, int maxval, std::size_t& offset,
                  char* error, std::size_t error_capacity);

// A whole d-*.pgm file -> disparity as stored (values above 2047 are kept: the conversion counts them).
HalStatus decode_depth(const std::uint8_t* data, std::size_t size, const char* path, std::uint16_t* disparity,
                       char* error, std::size_t error_capacity);
// A whole r-*.ppm file -> RGB8.
HalStatus decode_rgb(const std::uint8_t* data, std::size_t size, const char* path, std::uint8_t* rgb, char* error,
                     std::size_t error_capacity);
// The header and little-endian bytes of a depth file, into `out` (kMaxHeaderBytes + kDepthBytes).
std::size_t encode_depth(const std::uint16_t* disparity, std::uint8_t* out);
// The header of a colour file; the RGB bytes follow it unchanged.
std::size_t rgb_header(char* out, std::size_t capacity);

}  // namespace taskrec::hal::fakenect

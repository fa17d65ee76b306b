#include "hal/replay/fakenect_format.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace taskrec::hal::fakenect {

bool parse_index_line(const char* line, std::size_t length, IndexEntry& out) {
  char buf[256];
  if (length < 4 || length >= sizeof buf) return false;
  std::memcpy(buf, line, length);
  buf[length] = '\0';
  if ((buf[0] != 'd' && buf[0] != 'r' && buf[0] != 'a') || buf[1] != '-') return false;
  char* end = nullptr;
  const double t = std::strtod(buf + 2, &end);
  if (end == buf + 2 || *end != '-') return false;
  char* end2 = nullptr;
  const unsigned long ts = std::strtoul(end + 1, &end2, 10);
  if (end2 == end + 1 || (*end2 != '.' && *end2 != '-')) return false;
  out.type = buf[0];
  out.time_s = t;
  out.timestamp = static_cast<std::uint32_t>(ts);
  return true;
}

void format_file_name(char type, double time_s, std::uint32_t timestamp, char* out, std::size_t capacity) {
  const char* ext = type == 'd' ? "pgm" : type == 'r' ? "ppm" : "dump";
  std::snprintf(out, capacity, "%c-%f-%u.%s", type, time_s, static_cast<unsigned>(timestamp), ext);
}

namespace {

// Reads one unsigned decimal after optional whitespace.
bool header_number(const std::uint8_t* d, std::size_t size, std::size_t& pos, long& value) {
  while (pos < size && (d[pos] == ' ' || d[pos] == '\t' || d[pos] == '\n' || d[pos] == '\r')) ++pos;
  if (pos >= size || d[pos] < '0' || d[pos] > '9') return false;
  value = 0;
  while (pos < size && d[pos] >= '0' && d[pos] <= '9' && value < 1000000) value = value * 10 + (d[pos++] - '0');
  return true;
}

}  // namespace

bool parse_header(const std::uint8_t* d, std::size_t size, const char* magic, int maxval, std::size_t& offset,
                  char* error, std::size_t error_capacity) {
  if (size < 2 || d[0] != magic[0] || d[1] != magic[1]) {
    std::snprintf(error, error_capacity, "not a %s file (the first bytes are not `%s`)", magic, magic);
    return false;
  }
  std::size_t pos = 2;
  long w = 0, h = 0, m = 0;
  if (!header_number(d, size, pos, w) || !header_number(d, size, pos, h) || !header_number(d, size, pos, m) ||
      pos >= size || pos > kMaxHeaderBytes) {
    std::snprintf(error, error_capacity, "malformed %s header (expected `%s 640 480 %d`)", magic, magic, maxval);
    return false;
  }
  if (w != static_cast<long>(kWidth) || h != static_cast<long>(kHeight) || m != maxval) {
    std::snprintf(error, error_capacity, "header says %ldx%ld maxval %ld, expected 640x480 maxval %d", w, h, m,
                  maxval);
    return false;
  }
  offset = pos + 1;  // exactly one whitespace byte ends the header
  return true;
}

namespace {

// The header of an image file and the size of what follows it; `offset` is where the data starts.
HalStatus check_image(const std::uint8_t* data, std::size_t size, const char* path, const char* magic, int maxval,
                      std::size_t bytes, const char* what_data, std::size_t& offset, char* error,
                      std::size_t error_capacity) {
  char what[160];
  if (!parse_header(data, size, magic, maxval, offset, what, sizeof what)) {
    std::snprintf(error, error_capacity, "%s: %s", path, what);
    return HalStatus::kCorrupt;
  }
  if (size - offset != bytes) {
    std::snprintf(error, error_capacity, "%s: %s: %zu bytes of %s data, expected %zu", path,
                  size - offset < bytes ? "truncated" : "too long", size - offset, what_data, bytes);
    return HalStatus::kCorrupt;
  }
  return HalStatus::kOk;
}

}  // namespace

HalStatus decode_depth(const std::uint8_t* data, std::size_t size, const char* path, std::uint16_t* disparity,
                       char* error, std::size_t error_capacity) {
  std::size_t offset = 0;
  const HalStatus s = check_image(data, size, path, "P5", 65535, kDepthBytes, "depth", offset, error, error_capacity);
  if (s != HalStatus::kOk) return s;
  const std::uint8_t* p = data + offset;
  for (std::size_t k = 0; k < kPixels; ++k) disparity[k] = static_cast<std::uint16_t>(p[2 * k] | (p[2 * k + 1] << 8));
  return HalStatus::kOk;
}

HalStatus decode_rgb(const std::uint8_t* data, std::size_t size, const char* path, std::uint8_t* rgb, char* error,
                     std::size_t error_capacity) {
  std::size_t offset = 0;
  const HalStatus s = check_image(data, size, path, "P6", 255, kRgbBytes, "colour", offset, error, error_capacity);
  if (s != HalStatus::kOk) return s;
  std::memcpy(rgb, data + offset, kRgbBytes);
  return HalStatus::kOk;
}

std::size_t encode_depth(const std::uint16_t* disparity, std::uint8_t* out) {
  const int n = std::snprintf(reinterpret_cast<char*>(out), kMaxHeaderBytes, "P5 %zu %zu 65535\n", kWidth, kHeight);
  std::uint8_t* p = out + n;
  for (std::size_t k = 0; k < kPixels; ++k) {
    p[2 * k] = static_cast<std::uint8_t>(disparity[k] & 0xff);
    p[2 * k + 1] = static_cast<std::uint8_t>(disparity[k] >> 8);
  }
  return static_cast<std::size_t>(n) + kDepthBytes;
}

std::size_t rgb_header(char* out, std::size_t capacity) {
  return static_cast<std::size_t>(std::snprintf(out, capacity, "P6 %zu %zu 255\n", kWidth, kHeight));
}

}  // namespace taskrec::hal::fakenect

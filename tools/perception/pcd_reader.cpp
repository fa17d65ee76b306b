// PCD reader: the header, then the three encodings of PCL's io/pcd_io.cpp.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "tools/perception/lzf.hpp"
#include "tools/perception/point_cloud.hpp"

namespace taskrec::tools {

namespace {

struct Field {
  std::string name;
  std::size_t size = 0;
  char type = 0;  // F, U or I
  std::size_t count = 1;
  std::size_t offset = 0;  // bytes from the start of a point record
};

bool fail(std::string& error, const std::string& path, const std::string& what) {
  error = std::string(path).append(": ").append(what);
  return false;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool parse_size(const std::string& s, std::size_t& out) {
  if (s.empty() || s.size() > 12) return false;
  out = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + static_cast<std::size_t>(c - '0');
  }
  return true;
}

// One value of a field from its little-endian bytes.
double decode(const Field& f, const std::uint8_t* p) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'U': {
      std::uint64_t v = 0;
      std::memcpy(&v, p, f.size);
      return static_cast<double>(v);
    }
    default: {
      std::int64_t v = 0;
      std::memcpy(&v, p, f.size);
      const int shift = static_cast<int>(64 - 8 * f.size);
      return static_cast<double>(static_cast<std::int64_t>(static_cast<std::uint64_t>(v) << shift) >> shift);
    }
  }
}

void set_rgb(PointCloud& c, std::size_t i, std::uint32_t bits) {
  c.rgb[3 * i] = static_cast<std::uint8_t>((bits >> 16) & 0xff);
  c.rgb[3 * i + 1] = static_cast<std::uint8_t>((bits >> 8) & 0xff);
  c.rgb[3 * i + 2] = static_cast<std::uint8_t>(bits & 0xff);
}

}  // namespace

bool read_pcd(const std::string& path, PointCloud& cloud, std::string& error) {
  std::string bytes;
  if (hal::read_whole_file(path, kMaxPcdBytes, bytes, error) != hal::HalStatus::kOk) return false;
  return parse_pcd(bytes, path, cloud, error);
}

bool parse_pcd(const std::string& bytes, const std::string& path, PointCloud& cloud, std::string& error) {

  std::vector<Field> fields;
  bool have_size = false, have_type = false, have_width = false, have_height = false, have_points = false;
  std::size_t width = 0, height = 1, points = 0;
  std::string data;
  std::size_t pos = 0;
  int line_no = 0;
  while (data.empty()) {
    if (pos >= bytes.size()) return fail(error, path, "header: no DATA line");
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string where = std::string("header line ").append(std::to_string(line_no)).append(": ");
    const std::string& key = w[0];
    const std::size_t n = w.size() - 1;
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      if (n == 0) return fail(error, path, std::string(where).append("FIELDS lists no field"));
      fields.assign(n, Field{});
      for (std::size_t k = 0; k < n; ++k) fields[k].name = w[k + 1];
      continue;
    }
    if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (fields.empty()) return fail(error, path, std::string(where).append(key).append(" before FIELDS"));
      if (n != fields.size())
        return fail(error, path, std::string(where).append(key).append(" has ").append(std::to_string(n))
                                     .append(" entries for ").append(std::to_string(fields.size())).append(" fields"));
      for (std::size_t k = 0; k < n; ++k) {
        const std::string& v = w[k + 1];
        std::size_t x = 0;
        if (key == "TYPE") {
          if (v.size() != 1 || (v[0] != 'F' && v[0] != 'U' && v[0] != 'I'))
            return fail(error, path, std::string(where).append("TYPE of field `").append(hal::excerpt(fields[k].name))
                                         .append("` is `").append(hal::excerpt(v)).append("`, not F, U or I"));
          fields[k].type = v[0];
        } else if (!parse_size(v, x) || (key == "SIZE" && x != 1 && x != 2 && x != 4 && x != 8) ||
                   (key == "COUNT" && x == 0)) {
          return fail(error, path, std::string(where).append(key).append(" of field `").append(hal::excerpt(fields[k].name))
                                       .append("` is `").append(hal::excerpt(v)).append("`"));
        } else if (key == "SIZE") {
          fields[k].size = x;
        } else {
          fields[k].count = x;
        }
      }
      if (key == "SIZE") have_size = true;
      if (key == "TYPE") have_type = true;
      continue;
    }
    if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::size_t x = 0;
      if (n != 1 || !parse_size(w[1], x))
        return fail(error, path, std::string(where).append(key).append(" is not a whole number"));
      if (key == "WIDTH") width = x, have_width = true;
      if (key == "HEIGHT") height = x, have_height = true;
      if (key == "POINTS") points = x, have_points = true;
      continue;
    }
    if (key == "DATA") {
      if (n != 1 || (w[1] != "ascii" && w[1] != "binary" && w[1] != "binary_compressed"))
        return fail(error, path, std::string(where).append("DATA is not ascii, binary or binary_compressed"));
      data = w[1];
      continue;
    }
    return fail(error, path, std::string(where).append("unknown header field `").append(hal::excerpt(key)).append("`"));
  }
  if (fields.empty()) return fail(error, path, "header: no FIELDS");
  if (!have_size) return fail(error, path, "header: no SIZE");
  if (!have_type) return fail(error, path, "header: no TYPE");
  if (!have_width) return fail(error, path, "header: no WIDTH");
  if (!have_height) height = 1;
  std::size_t area = 0;
  if (__builtin_mul_overflow(width, height, &area))
    return fail(error, path, std::string("header: WIDTH x HEIGHT = ").append(std::to_string(width)).append(" x ")
                                 .append(std::to_string(height)).append(" overflows"));
  if (!have_points) points = area;
  if (area != points)
    return fail(error, path, std::string("header: WIDTH x HEIGHT = ").append(std::to_string(area))
                                 .append(" but POINTS = ").append(std::to_string(points)));
  std::size_t record = 0;
  int ix = -1, iy = -1, iz = -1, irgb = -1;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    Field& f = fields[k];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      return fail(error, path, std::string("header: SIZE of float field `").append(hal::excerpt(f.name)).append("` is not 4 or 8"));
    f.offset = record;
    std::size_t bytes_per_field = 0;
    if (__builtin_mul_overflow(f.size, f.count, &bytes_per_field) ||
        __builtin_add_overflow(record, bytes_per_field, &record))
      return fail(error, path, std::string("header: the record size overflows at field `").append(hal::excerpt(f.name))
                                   .append("`"));
    const int idx = static_cast<int>(k);
    if (f.name == "x") ix = idx;
    if (f.name == "y") iy = idx;
    if (f.name == "z") iz = idx;
    if ((f.name == "rgb" || f.name == "rgba") && f.size == 4 && f.count == 1) irgb = idx;
  }
  if (ix < 0 || iy < 0 || iz < 0) return fail(error, path, "header: FIELDS has no x, y and z");
  for (int i : {ix, iy, iz})
    if (fields[static_cast<std::size_t>(i)].type != 'F' || fields[static_cast<std::size_t>(i)].count != 1)
      return fail(error, path, std::string("header: field `").append(hal::excerpt(fields[static_cast<std::size_t>(i)].name))
                                   .append("` is not one float"));

  // Every header count is checked against the bytes that follow before anything is allocated.
  const std::size_t available = pos <= bytes.size() ? bytes.size() - pos : 0;
  std::size_t need = 0;
  if (__builtin_mul_overflow(points, record, &need))
    return fail(error, path, std::string("header: POINTS ").append(std::to_string(points)).append(" x ")
                                 .append(std::to_string(record)).append(" bytes per point overflows"));
  std::size_t values = 0;  // numbers per point in ascii
  for (const Field& f : fields) values += f.count;
  // An ascii point takes at least a digit and a separator: a bound on POINTS without reading the rows.
  if (data == "ascii" && points > 0 && (available + 1) / 2 < points)
    return fail(error, path, std::string("ascii data truncated: ").append(std::to_string(available))
                                 .append(" bytes cannot hold POINTS ").append(std::to_string(points)));
  if (data == "binary" && available < need)
    return fail(error, path, std::string("binary data truncated: ").append(std::to_string(available))
                                 .append(" bytes, ").append(std::to_string(need)).append(" expected"));
  if (data == "binary_compressed" && available < 8)
    return fail(error, path, "binary_compressed data truncated: no size words");
  if (data == "binary_compressed") {
    std::uint32_t packed = 0;
    std::memcpy(&packed, bytes.data() + pos, 4);
    if (available - 8 < packed)
      return fail(error, path, std::string("binary_compressed data truncated: ").append(std::to_string(available - 8))
                                   .append(" bytes, ").append(std::to_string(packed)).append(" stated"));
    // An LZF back-reference of at most 264 bytes takes 3 bytes of the stream: no stream expands more than 88 times.
    if (need / 88 > packed)
      return fail(error, path, std::string("binary_compressed: ").append(std::to_string(packed))
                                   .append(" compressed bytes cannot hold the ").append(std::to_string(need))
                                   .append(" bytes of POINTS ").append(std::to_string(points)));
  }

  cloud = PointCloud{};
  cloud.width = width;
  cloud.height = height;
  cloud.has_rgb = irgb >= 0;
  cloud.xyz.assign(3 * points, 0.0f);
  if (cloud.has_rgb) cloud.rgb.assign(3 * points, 0);
  const int xyz_index[3] = {ix, iy, iz};

  if (data == "ascii") {
    std::size_t i = 0;
    std::vector<double> values;
    std::uint32_t rgb_bits = 0;
    while (i < points) {
      if (pos >= bytes.size())
        return fail(error, path, std::string("ascii data truncated: ").append(std::to_string(i))
                                     .append(" of ").append(std::to_string(points)).append(" points"));
      std::size_t end = bytes.find('\n', pos);
      if (end == std::string::npos) end = bytes.size();
      const std::string line = bytes.substr(pos, end - pos);
      pos = end + 1;
      ++line_no;
      const auto w = words(line);
      if (w.empty()) continue;
      std::size_t t = 0;
      for (std::size_t k = 0; k < fields.size(); ++k) {
        const Field& f = fields[k];
        for (std::size_t c = 0; c < f.count; ++c, ++t) {
          if (t >= w.size())
            return fail(error, path, std::string("line ").append(std::to_string(line_no)).append(": field `")
                                         .append(hal::excerpt(f.name)).append("` missing"));
          const std::string& s = w[t];
          char* stop = nullptr;
          const double v = std::strtod(s.c_str(), &stop);
          if (stop == s.c_str() || *stop != '\0')
            return fail(error, path, std::string("line ").append(std::to_string(line_no)).append(": field `")
                                         .append(hal::excerpt(f.name)).append("` is `").append(hal::excerpt(s)).append("`, not a number"));
          // A value the field's type cannot hold (beyond a float, a packed colour outside 32 bits) is refused:
          // converting it would be undefined.
          const bool fits = f.type == 'F' ? !(std::fabs(v) > std::numeric_limits<float>::max()) || std::isinf(v)
                            : f.type == 'U' ? v >= 0 && v <= 4294967295.0 && v == std::floor(v)
                                            : v >= -2147483648.0 && v <= 4294967295.0 && v == std::floor(v);
          if (!fits)
            return fail(error, path, std::string("line ").append(std::to_string(line_no)).append(": field `")
                                         .append(hal::excerpt(f.name)).append("` is `").append(hal::excerpt(s))
                                         .append("`, beyond what its type ").append(1, f.type).append(" ")
                                         .append(std::to_string(f.size)).append(" holds"));
          if (static_cast<int>(k) == irgb) {
            if (f.type == 'F') {
              const float fv = static_cast<float>(v);
              std::memcpy(&rgb_bits, &fv, 4);
            } else {
              rgb_bits = static_cast<std::uint32_t>(static_cast<std::int64_t>(v));
            }
            set_rgb(cloud, i, rgb_bits);
          }
          for (int a = 0; a < 3; ++a)
            if (static_cast<int>(k) == xyz_index[a]) cloud.xyz[3 * i + static_cast<std::size_t>(a)] = static_cast<float>(v);
        }
      }
      if (t != w.size())
        return fail(error, path, std::string("line ").append(std::to_string(line_no)).append(": ")
                                     .append(std::to_string(w.size())).append(" values, ").append(std::to_string(t))
                                     .append(" expected"));
      ++i;
    }
    return true;
  }

  const std::uint8_t* raw = reinterpret_cast<const std::uint8_t*>(bytes.data()) + std::min(pos, bytes.size());
  std::vector<std::uint8_t> columns;
  const std::uint8_t* body = raw;
  bool by_column = false;
  if (data != "binary") {
    if (available < 8) return fail(error, path, "binary_compressed data truncated: no size words");
    std::uint32_t packed = 0, unpacked = 0;
    std::memcpy(&packed, raw, 4);
    std::memcpy(&unpacked, raw + 4, 4);
    if (unpacked != need)
      return fail(error, path, std::string("binary_compressed uncompressed size is ").append(std::to_string(unpacked))
                                   .append(" bytes, the header's fields need ").append(std::to_string(need)));
    if (available - 8 < packed)
      return fail(error, path, std::string("binary_compressed data truncated: ").append(std::to_string(available - 8))
                                   .append(" bytes, ").append(std::to_string(packed)).append(" stated"));
    columns.assign(need, 0);
    std::string lzf_error;
    if (need > 0 && !lzf_decompress(raw + 8, packed, columns.data(), need, lzf_error))
      return fail(error, path, std::string("binary_compressed data: ").append(lzf_error));
    body = columns.data();
    by_column = true;
  }
  for (std::size_t i = 0; i < points; ++i) {
    for (int a = 0; a < 3; ++a) {
      const Field& f = fields[static_cast<std::size_t>(xyz_index[a])];
      const std::uint8_t* p = by_column ? body + points * f.offset + i * f.size : body + i * record + f.offset;
      const double v = decode(f, p);
      if (std::isfinite(v) && std::fabs(v) > std::numeric_limits<float>::max())
        return fail(error, path, std::string("point ").append(std::to_string(i)).append(": field `")
                                     .append(hal::excerpt(f.name)).append("` is beyond the range of a float"));
      cloud.xyz[3 * i + static_cast<std::size_t>(a)] = static_cast<float>(v);
    }
    if (irgb >= 0) {
      const Field& f = fields[static_cast<std::size_t>(irgb)];
      const std::uint8_t* p = by_column ? body + points * f.offset + i * f.size : body + i * record + f.offset;
      std::uint32_t bits = 0;
      std::memcpy(&bits, p, 4);
      set_rgb(cloud, i, bits);
    }
  }
  return true;
}

}  // namespace taskrec::tools

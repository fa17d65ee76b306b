#include "hal/replay/labels.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "algo/capacity.hpp"
#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "hal/frame.hpp"

namespace taskrec::hal {

namespace {

// The words of one line, split at spaces and tabs (a trailing '\r' is dropped).
std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> w;
  std::size_t at = 0;
  const std::size_t n = !line.empty() && line.back() == '\r' ? line.size() - 1 : line.size();
  while (at < n) {
    while (at < n && (line[at] == ' ' || line[at] == '\t')) ++at;
    const std::size_t start = at;
    while (at < n && line[at] != ' ' && line[at] != '\t') ++at;
    if (at > start) w.push_back(line.substr(start, at - start));
  }
  return w;
}

// A whole decimal number without a sign, as frame numbers and pixels are written.
bool whole(const std::string& s, std::uint64_t& out) {
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::strtoull(s.c_str(), nullptr, 10);
  return true;
}

bool real(const std::string& s, float& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtof(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno == 0 && std::isfinite(out);
}

// Each line of `path` that is neither empty nor a comment, with its number; an absent file has none.
// false with `error` when the file is there but cannot be read or `parse` refuses a line.
template <typename Parse>
bool each_line(const std::string& path, bool& exists, std::string& error, Parse parse) {
  std::string text;
  const HalStatus s = read_whole_file(path, kMaxTextFileBytes, text, error);
  exists = s != HalStatus::kMissingFile;
  if (s != HalStatus::kOk) return !exists;
  std::size_t at = 0;
  for (std::size_t number = 1; at < text.size(); ++number) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    const std::vector<std::string> w = words_of(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string where = std::string(path).append(":").append(std::to_string(number)).append(": ");
    if (!parse(w, number, where)) return false;
  }
  return true;
}

std::string frames_span(const std::vector<std::uint64_t>& frames) {
  return frames.empty() ? std::string("it holds no frame")
                        : "its frames are " + std::to_string(frames.front()) + " to " + std::to_string(frames.back());
}

}  // namespace

bool valid_label_name(const std::string& name) {
  if (name.empty() || name.size() >= capacity::kMaxNameLength) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::size_t format_segment(char* out, std::size_t n, std::uint64_t first, std::uint64_t last, Gesture g,
                           const char* object) {
  const int k = std::snprintf(out, n, "%llu %llu %s %s", static_cast<unsigned long long>(first),
                              static_cast<unsigned long long>(last), kGestureNames[static_cast<std::size_t>(g)],
                              object && *object ? object : "-");
  return k > 0 && static_cast<std::size_t>(k) < n ? static_cast<std::size_t>(k) : 0;
}

std::size_t format_pixel_view(char* out, std::size_t n, std::uint64_t frame, int u, int v, const char* label) {
  const int k = std::snprintf(out, n, "%llu %d %d %s", static_cast<unsigned long long>(frame), u, v, label);
  return k > 0 && static_cast<std::size_t>(k) < n ? static_cast<std::size_t>(k) : 0;
}

std::size_t format_point_view(char* out, std::size_t n, std::uint64_t frame, float x, float y, float z,
                              const char* label) {
  // %.9g: a float reads back exactly.
  const int k = std::snprintf(out, n, "%llu %.9g %.9g %.9g %s", static_cast<unsigned long long>(frame),
                              static_cast<double>(x), static_cast<double>(y), static_cast<double>(z), label);
  return k > 0 && static_cast<std::size_t>(k) < n ? static_cast<std::size_t>(k) : 0;
}

HalStatus read_labels(const std::string& dir, const std::vector<std::uint64_t>& frames, RecordingLabels& out,
                      std::string& error) {
  out = RecordingLabels{};
  const std::string labels_path = dir + "/labels.txt";
  const auto parse_segment = [&](const std::vector<std::string>& w, std::size_t number, const std::string& where) {
    if (w[0] == "task") {
      if (w.size() != 2 || !valid_label_name(w[1])) {
        error = where + "expected `task NAME` (a name of [a-z0-9_], below " +
                std::to_string(capacity::kMaxNameLength) + " bytes)";
        return false;
      }
      if (!out.task.empty()) {
        error = where + "a second task line (a recording shows one task)";
        return false;
      }
      out.task = w[1];
      return true;
    }
    if (w.size() != 4) {
      error = where + "expected `first_frame last_frame gesture object`, found " + std::to_string(w.size()) +
              " fields";
      return false;
    }
    LabelSegment s;
    s.line = number;
    if (!whole(w[0], s.first) || !whole(w[1], s.last)) {
      error = where + "`" + excerpt(whole(w[0], s.first) ? w[1] : w[0]) + "` is not a frame number";
      return false;
    }
    const int g = gesture_from_name(w[2].c_str());
    if (g < 0) {
      std::string known;
      for (const char* name : kGestureNames) known.append(known.empty() ? "" : ", ").append(name);
      error = where + "unknown gesture `" + excerpt(w[2]) + "` (known: " + known + ")";
      return false;
    }
    s.gesture = static_cast<Gesture>(g);
    if (w[3] != "-") {
      if (!valid_label_name(w[3])) {
        error = where + "object `" + excerpt(w[3]) + "` is not a name of [a-z0-9_] (or `-` for none)";
        return false;
      }
      s.object = w[3];
    }
    if (s.last < s.first) {
      error = where + "the segment ends (" + w[1] + ") before it starts (" + w[0] + ")";
      return false;
    }
    if (!out.segments.empty() && s.first <= out.segments.back().last) {
      error = where + "the segment starts at " + w[0] + ", not after the one before, which ends at " +
              std::to_string(out.segments.back().last);
      return false;
    }
    if (frames.empty() || s.first < frames.front() || s.last > frames.back()) {
      error = where + "frames " + w[0] + " to " + w[1] + " are not in the recording (" + frames_span(frames) + ")";
      return false;
    }
    out.segments.push_back(std::move(s));
    return true;
  };
  if (!each_line(labels_path, out.has_labels, error, parse_segment)) return HalStatus::kCorrupt;
  if (out.has_labels && out.task.empty()) {
    error = labels_path + ": no `task NAME` line";
    return HalStatus::kCorrupt;
  }
  const std::string views_path = dir + "/objects.txt";
  const auto parse_view = [&](const std::vector<std::string>& w, std::size_t number, const std::string& where) {
    if (w.size() != 4 && w.size() != 5) {
      error = where + "expected `frame u v label` or `frame x y z label`, found " + std::to_string(w.size()) +
              " fields";
      return false;
    }
    ObjectView v;
    v.line = number;
    v.pixel = w.size() == 4;
    if (!whole(w[0], v.frame)) {
      error = where + "`" + excerpt(w[0]) + "` is not a frame number";
      return false;
    }
    if (!std::binary_search(frames.begin(), frames.end(), v.frame)) {
      error = where + "frame " + w[0] + " is not in the recording (" + frames_span(frames) + ")";
      return false;
    }
    if (v.pixel) {
      std::uint64_t u = 0, vv = 0;
      if (!whole(w[1], u) || !whole(w[2], vv) || u >= kWidth || vv >= kHeight) {
        error = where + "pixel `" + excerpt(w[1]) + " " + excerpt(w[2]) + "` is not in the " +
                std::to_string(kWidth) + "x" + std::to_string(kHeight) + " colour image";
        return false;
      }
      v.u = static_cast<int>(u), v.v = static_cast<int>(vv);
    } else if (!real(w[1], v.x) || !real(w[2], v.y) || !real(w[3], v.z) || !(v.z > 0.0f)) {
      error = where + "point `" + excerpt(w[1]) + " " + excerpt(w[2]) + " " + excerpt(w[3]) +
              "` is not a finite point in front of the camera (metres, z > 0)";
      return false;
    }
    v.label = w.back();
    if (!valid_label_name(v.label)) {
      error = where + "label `" + excerpt(v.label) + "` is not a name of [a-z0-9_]";
      return false;
    }
    out.views.push_back(std::move(v));
    return true;
  };
  if (!each_line(views_path, out.has_views, error, parse_view)) return HalStatus::kCorrupt;
  return HalStatus::kOk;
}

bool write_labels(const std::string& dir, const RecordingLabels& labels, std::string& error) {
  char line[256];
  const auto write = [&](const char* name, const std::string& text) {
    const std::string path = dir + "/" + name;
    char why[512];
    const void* parts[1] = {text.data()};
    const std::size_t sizes[1] = {text.size()};
    if (write_file(path.c_str(), parts, sizes, 1, why, sizeof why) == HalStatus::kOk) return true;
    error = why;
    return false;
  };
  if (labels.has_labels) {
    if (!valid_label_name(labels.task)) {
      error = "labels.txt: the task `" + excerpt(labels.task) + "` is not a name of [a-z0-9_]";
      return false;
    }
    std::string text = "# first_frame last_frame gesture object (docs/hal.md)\ntask " + labels.task + "\n";
    for (const LabelSegment& s : labels.segments) {
      if (!s.object.empty() && !valid_label_name(s.object)) {
        error = "labels.txt: the object `" + excerpt(s.object) + "` is not a name of [a-z0-9_]";
        return false;
      }
      const std::size_t n = format_segment(line, sizeof line, s.first, s.last, s.gesture, s.object.c_str());
      text.append(line, n).append("\n");
    }
    if (!write("labels.txt", text)) return false;
  }
  if (labels.has_views) {
    std::string text = "# frame u v label | frame x y z label (docs/hal.md)\n";
    for (const ObjectView& v : labels.views) {
      if (!valid_label_name(v.label)) {
        error = "objects.txt: the label `" + excerpt(v.label) + "` is not a name of [a-z0-9_]";
        return false;
      }
      const std::size_t n = v.pixel ? format_pixel_view(line, sizeof line, v.frame, v.u, v.v, v.label.c_str())
                                    : format_point_view(line, sizeof line, v.frame, v.x, v.y, v.z, v.label.c_str());
      text.append(line, n).append("\n");
    }
    if (!write("objects.txt", text)) return false;
  }
  return true;
}

}  // namespace taskrec::hal

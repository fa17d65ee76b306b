#include "hal/replay/recording_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "hal/common/raw_file.hpp"
#include "hal/replay/fakenect_format.hpp"
#include "hal/replay/labels.hpp"

namespace taskrec::hal {

RecordingWriter::~RecordingWriter() { close(); }

bool RecordingWriter::close() {
  const bool ok = end_segment();
  for (int* fd : {&index_fd_, &skeleton_fd_, &truth_fd_, &faults_fd_, &labels_fd_, &views_fd_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
  return ok;
}

bool RecordingWriter::end_segment() {
  if (!segment_open_ || labels_fd_ < 0) return true;
  segment_open_ = false;
  char text[256];
  const char* object = segment_object_ >= 0 && static_cast<std::size_t>(segment_object_) < objects_.size()
                           ? objects_[static_cast<std::size_t>(segment_object_)].c_str()
                           : "";
  std::size_t n = format_segment(text, sizeof text - 1, segment_first_, segment_last_, segment_gesture_, object);
  text[n++] = '\n';
  return line(labels_fd_, text, n);
}

// A gesture segment is a run of frames with one (gesture, object) other than rest; a frame missing from
// the stream (a drop) does not end it.
bool RecordingWriter::label(const GroundTruth& truth, std::uint64_t frame) {
  if (labels_fd_ >= 0) {
    const bool same = segment_open_ && truth.gesture == segment_gesture_ && truth.gesture_object == segment_object_;
    if (same) {
      segment_last_ = frame;
    } else {
      if (!end_segment()) return false;
      if (truth.gesture != Gesture::kRest) {
        segment_open_ = true;
        segment_first_ = segment_last_ = frame;
        segment_gesture_ = truth.gesture;
        segment_object_ = truth.gesture_object;
      }
    }
  }
  if (views_fd_ >= 0 && frame % view_every_ == 0) {
    char text[256];
    for (std::size_t o = 0; o < objects_.size() && o < truth.view_pixels.size(); ++o) {
      if (truth.view_pixels[o] < min_view_pixels_) continue;
      std::size_t n = format_pixel_view(text, sizeof text - 1, frame, truth.view_u[o], truth.view_v[o],
                                        objects_[o].c_str());
      text[n++] = '\n';
      if (!line(views_fd_, text, n)) return false;
    }
  }
  return true;
}

bool RecordingWriter::open(const std::string& dir, const RecordingInfo& info, std::string& error) {
  close();
  dir_ = dir;
  frames_ = 0;
  refused_existing_ = false;
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    error = std::string("cannot create the recording folder ").append(dir).append(": ").append(std::strerror(errno));
    return false;
  }
  const std::string old_index = dir + "/INDEX.txt";
  struct stat st {};
  if (::stat(old_index.c_str(), &st) == 0) {
    if (!info.overwrite) {
      refused_existing_ = true;
      error = std::string(dir).append(": holds a recording already (INDEX.txt); --overwrite replaces it");
      return false;
    }
    std::string text;
    if (read_whole_file(old_index, kMaxTextFileBytes, text, error) != HalStatus::kOk) return false;
    std::size_t at = 0;
    while (at < text.size()) {
      std::size_t end = text.find('\n', at);
      if (end == std::string::npos) end = text.size();
      std::string name = text.substr(at, end - at);
      at = end + 1;
      if (!name.empty() && name.back() == '\r') name.pop_back();
      fakenect::IndexEntry e;
      // Only names of fakenect's form inside the folder: never a path elsewhere.
      if (name.find('/') != std::string::npos || !fakenect::parse_index_line(name.c_str(), name.size(), e)) continue;
      if (::unlink((dir + "/" + name).c_str()) != 0 && errno != ENOENT) {
        error = std::string("cannot remove ").append(dir).append("/").append(name).append(": ").append(std::strerror(errno));
        return false;
      }
    }
  }
  const auto create = [&](const char* name, int& fd) {
    const std::string path = dir + "/" + name;
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) error = std::string("cannot create ").append(path).append(": ").append(std::strerror(errno));
    return fd >= 0;
  };
  if (!create("INDEX.txt", index_fd_) || !create("skeleton.txt", skeleton_fd_) || !create("truth.txt", truth_fd_) ||
      !create("faults.txt", faults_fd_))
    return false;
  std::string meta = "# taskrec recording: fakenect's format plus skeleton.txt and truth.txt (docs/hal.md)\n";
  meta.append("source ").append(info.source).append("\n");
  meta.append("disparity_registered ").append(info.disparity_registered ? "1" : "0").append("\n");
  meta.append("frame_period_us ").append(std::to_string(info.frame_period_us)).append("\n");
  if (!info.objects.empty()) {
    meta.append("objects");
    for (const auto& o : info.objects) meta.append(" ").append(o);
    meta.append("\n");
  }
  const std::string meta_path = dir + "/taskrec.txt";
  const void* parts[1] = {meta.data()};
  const std::size_t sizes[1] = {meta.size()};
  if (write_file(meta_path.c_str(), parts, sizes, 1, error_, sizeof error_) != HalStatus::kOk) {
    error = error_;
    return false;
  }
  const char* header = "# frame time_us tracked, then x y z confidence (metres, colour camera frame) of "
                       "right_hand left_hand right_elbow left_elbow torso\n";
  const char* truth_header = "# frame gesture gesture_object in_hand subtask_action subtask_object slice_end "
                             "(objects: indices into `objects` of taskrec.txt, -1 none; subtask_action: gesture "
                             "index, -1 none)\n";
  const char* faults_header = "# camera time_us status message | skeleton frame status message (the live "
                              "faults of the stream, which a replay reports again)\n";
  if (!append_all(skeleton_fd_, header, std::strlen(header)) ||
      !append_all(truth_fd_, truth_header, std::strlen(truth_header)) ||
      !append_all(faults_fd_, faults_header, std::strlen(faults_header))) {
    error = std::string("cannot write to ").append(dir);
    return false;
  }
  objects_ = info.objects;
  view_every_ = info.view_every;
  min_view_pixels_ = info.min_view_pixels;
  segment_open_ = false;
  if (!info.task.empty() || info.view_every > 0) {
    for (const auto& o : info.objects) {
      if (!valid_label_name(o)) {
        error = std::string("recording labels: the object name `").append(o).append("` is not a name of [a-z0-9_]");
        return false;
      }
    }
  }
  if (!info.task.empty()) {
    if (!valid_label_name(info.task)) {
      error = std::string("recording labels: the task `").append(info.task).append("` is not a name of [a-z0-9_]");
      return false;
    }
    if (!create("labels.txt", labels_fd_)) return false;
    const std::string head = "# first_frame last_frame gesture object, from the simulator's truth (docs/hal.md)\ntask " +
                             info.task + "\n";
    if (!append_all(labels_fd_, head.data(), head.size())) {
      error = std::string("cannot write to ").append(dir).append("/labels.txt");
      return false;
    }
  }
  if (info.view_every > 0) {
    if (!create("objects.txt", views_fd_)) return false;
    const char* head = "# frame u v label: a colour pixel on each object in view, from the simulator's truth (docs/hal.md)\n";
    if (!append_all(views_fd_, head, std::strlen(head))) {
      error = std::string("cannot write to ").append(dir).append("/objects.txt");
      return false;
    }
  }
  depth_file_.assign(fakenect::kMaxHeaderBytes + fakenect::kDepthBytes, 0);
  return true;
}

bool RecordingWriter::line(int fd, const char* text, std::size_t n) {
  if (append_all(fd, text, n)) return true;
  std::snprintf(error_, sizeof error_, "cannot write to the recording %s: %s", dir_.c_str(), std::strerror(errno));
  return false;
}

HalStatus RecordingWriter::fault_line(const char* stream, long long key, HalStatus status, const char* message) {
  if (faults_fd_ < 0) {
    std::snprintf(error_, sizeof error_, "recording: a fault written before a successful open()");
    return HalStatus::kInvalidArgument;
  }
  char text[640];
  int n = std::snprintf(text, sizeof text - 1, "%s %lld %s ", stream, key, to_string(status));
  // The message on one line: a line break or another control byte would end or break the record.
  for (const char* m = message; *m && n < static_cast<int>(sizeof text) - 2; ++m) {
    const auto b = static_cast<unsigned char>(*m);
    text[n++] = b < 0x20 || b == 0x7f ? ' ' : *m;
  }
  text[n++] = '\n';
  return line(faults_fd_, text, static_cast<std::size_t>(n)) ? HalStatus::kOk : HalStatus::kCorrupt;
}

HalStatus RecordingWriter::write_camera_fault(std::int64_t time_us, HalStatus status, const char* message) {
  return fault_line("camera", static_cast<long long>(time_us), status, message);
}

HalStatus RecordingWriter::write_skeleton_fault(std::uint64_t frame, HalStatus status, const char* message) {
  return fault_line("skeleton", static_cast<long long>(frame), status, message);
}

HalStatus RecordingWriter::write(const RgbdFrame& frame, const Skeleton* skeleton, const GroundTruth* truth) {
  if (index_fd_ < 0) {
    std::snprintf(error_, sizeof error_, "recording: write() before a successful open()");
    return HalStatus::kInvalidArgument;
  }
  const double t = static_cast<double>(frame.time_us) * 1e-6;
  char name[96];
  char text[512];
  // Depth, then colour, as `record` lists them.
  fakenect::format_file_name('d', t, frame.device_timestamp, name, sizeof name);
  std::snprintf(path_, sizeof path_, "%s/%s", dir_.c_str(), name);
  const std::size_t dn = fakenect::encode_depth(frame.disparity, depth_file_.data());
  const void* dparts[1] = {depth_file_.data()};
  const std::size_t dsizes[1] = {dn};
  HalStatus s = write_file(path_, dparts, dsizes, 1, error_, sizeof error_);
  if (s != HalStatus::kOk) return s;
  int n = std::snprintf(text, sizeof text, "%s\n", name);
  if (!line(index_fd_, text, static_cast<std::size_t>(n))) return HalStatus::kCorrupt;
  if (frame.has_rgb) {
    fakenect::format_file_name('r', t, frame.device_timestamp, name, sizeof name);
    std::snprintf(path_, sizeof path_, "%s/%s", dir_.c_str(), name);
    char header[32];
    const std::size_t hn = fakenect::rgb_header(header, sizeof header);
    const void* parts[2] = {header, frame.rgb};
    const std::size_t sizes[2] = {hn, fakenect::kRgbBytes};
    s = write_file(path_, parts, sizes, 2, error_, sizeof error_);
    if (s != HalStatus::kOk) return s;
    n = std::snprintf(text, sizeof text, "%s\n", name);
    if (!line(index_fd_, text, static_cast<std::size_t>(n))) return HalStatus::kCorrupt;
  }
  if (skeleton) {
    n = std::snprintf(text, sizeof text, "%llu %lld %d", static_cast<unsigned long long>(frame.number),
                      static_cast<long long>(skeleton->time_us), skeleton->tracked ? 1 : 0);
    for (const auto& j : skeleton->joints) {
      n += std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), " %.9g %.9g %.9g %.9g",
                         static_cast<double>(j.x), static_cast<double>(j.y), static_cast<double>(j.z),
                         static_cast<double>(j.confidence));
    }
    n += std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), "\n");
    if (!line(skeleton_fd_, text, static_cast<std::size_t>(n))) return HalStatus::kCorrupt;
  }
  if (truth) {
    n = std::snprintf(text, sizeof text, "%llu %s %d %d %d %d %d\n", static_cast<unsigned long long>(frame.number),
                      kGestureNames[static_cast<std::size_t>(truth->gesture)], truth->gesture_object, truth->in_hand,
                      truth->subtask_action, truth->subtask_object, truth->slice_end ? 1 : 0);
    if (!line(truth_fd_, text, static_cast<std::size_t>(n))) return HalStatus::kCorrupt;
    if (!label(*truth, frame.number)) return HalStatus::kCorrupt;
  }
  ++frames_;
  return HalStatus::kOk;
}

}  // namespace taskrec::hal

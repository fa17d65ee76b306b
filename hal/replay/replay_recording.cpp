#include "hal/replay/replay_recording.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"
#include "hal/replay/fakenect_format.hpp"

namespace taskrec::hal {

ReplayRecording::ReplayRecording(std::string dir, const KinectModel& model, const Clock* clock,
                                 std::int64_t max_gap_us)
    : dir_(std::move(dir)), model_(model), clock_(clock), max_gap_us_(max_gap_us) {
  table_.build(model_);
}

namespace {

// The whole of one of the recording's text files. `exists` is false when it is absent (the optional files
// then count as not recorded); a file that is there but is not a regular file of bounded size is an error.
bool read_text(const std::string& path, std::string& text, bool& exists, std::string& what) {
  const HalStatus s = read_whole_file(path, kMaxTextFileBytes, text, what);
  exists = s != HalStatus::kMissingFile;
  return s == HalStatus::kOk;
}

// Each line of one of the recording's optional files that is neither empty nor a `#` comment, with its
// "path:line: " prefix for messages; `parse(line, where)` refuses the file by returning false (with
// `what` set). An absent file has no lines; one that is there but cannot be read is refused.
template <typename Parse>
bool for_each_record(const std::string& path, std::string& what, Parse parse) {
  std::string text;
  bool exists = false;
  if (!read_text(path, text, exists, what)) return !exists;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const std::string where = std::string(path).append(":").append(std::to_string(number)).append(": ");
    if (!parse(line, where)) return false;
  }
  return true;
}

// The first entry of a list sorted by key whose key is in [lo, hi], or nullptr.
template <typename T>
const T* find_key(const std::vector<T>& list, long long lo, long long hi) {
  std::size_t a = 0, b = list.size();
  while (a < b) {
    const std::size_t mid = (a + b) / 2;
    if (list[mid].key < lo) a = mid + 1;
    else b = mid;
  }
  return a < list.size() && list[a].key <= hi ? &list[a] : nullptr;
}

}  // namespace

bool ReplayRecording::load_index(std::string& what) {
  const std::string path = dir_ + "/INDEX.txt";
  std::string text;
  bool exists = false;
  if (!read_text(path, text, exists, what)) {
    if (!exists) what = std::string(path).append(": cannot open (a fakenect recording needs INDEX.txt)");
    return false;
  }
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    fakenect::IndexEntry e;
    if (!fakenect::parse_index_line(line.c_str(), line.size(), e)) {
      what = std::string(path).append(":").append(std::to_string(number)).append(": `").append(excerpt(line)).append(
          "` is not a fakenect file name (d-<time>-<timestamp>.pgm, r-...ppm or a-...dump)");
      return false;
    }
    if (e.type == 'a') continue;
    auto& list = e.type == 'd' ? depth_ : rgb_;
    if (list.size() >= capacity::kMaxRecordedFrames) {
      what = std::string(path).append(": more than kMaxRecordedFrames ").append(
          std::to_string(capacity::kMaxRecordedFrames)).append(" frames");
      return false;
    }
    list.push_back({line, e.time_s, e.timestamp, -1});
  }
  if (depth_.empty()) {
    what = std::string(path).append(": lists no depth frame (d-*.pgm)");
    return false;
  }
  // Each depth frame takes the colour frame nearest in time, within half a frame period.
  std::size_t r = 0;
  for (auto& d : depth_) {
    while (r + 1 < rgb_.size() && std::fabs(rgb_[r + 1].time_s - d.time_s) <= std::fabs(rgb_[r].time_s - d.time_s))
      ++r;
    if (r < rgb_.size() && std::fabs(rgb_[r].time_s - d.time_s) <= 0.5 * static_cast<double>(period_us_) * 1e-6)
      d.rgb = static_cast<int>(r);
  }
  return true;
}

bool ReplayRecording::load_meta(std::string& what) {
  // Absent: a plain fakenect recording, a Kinect's.
  return for_each_record(dir_ + "/taskrec.txt", what, [&](const std::string& line, const std::string& where) {
    std::istringstream ls(line);
    std::string key, value;
    ls >> key >> value;
    if (key == "source") {
      // The source decides how frames are numbered (grab()): only the two recorders' values are known.
      if (value != "sim" && value != "kinect") {
        what = where + "source is `" + excerpt(value) + "`, expected sim or kinect";
        return false;
      }
      source_ = value;
    } else if (key == "disparity_registered") {
      if (value != "0" && value != "1") {
        what = where + "disparity_registered must be 0 or 1";
        return false;
      }
      registered_ = value == "1";
    } else if (key == "frame_period_us") {
      char* end = nullptr;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || v < 1000 || v > 1000000) {
        what = where + "frame_period_us must be an integer in [1000, 1000000]";
        return false;
      }
      period_us_ = v;
    } else if (key == "objects") {
      std::string name = value;
      do objects_.push_back(name);
      while (ls >> name);
    } else {
      what = where + "unknown key `" + excerpt(key) + "`";
      return false;
    }
    return true;
  });
}

bool ReplayRecording::load_skeleton(std::string& what) {
  // Absent: no skeleton stream (libfreenect).
  return for_each_record(dir_ + "/skeleton.txt", what, [&](const std::string& line, const std::string& where) {
    std::istringstream ls(line);
    std::string words[3 + 4 * kJoints], extra;
    std::size_t n = 0;
    while (n < std::size(words) && ls >> words[n]) ++n;
    if (n < std::size(words) || (ls >> extra)) {
      what = where + "expected `frame time_us tracked` and 5 x (x y z confidence), found " +
             std::to_string(n + (extra.empty() ? 0 : 1)) + (extra.empty() ? "" : " or more") + " values";
      return false;
    }
    Skeleton s;
    char* end = nullptr;
    const unsigned long long frame = std::strtoull(words[0].c_str(), &end, 10);
    if (words[0][0] == '-' || *end != '\0') {
      what = where + "frame `" + excerpt(words[0]) + "` is not a frame number";
      return false;
    }
    const long long time_us = std::strtoll(words[1].c_str(), &end, 10);
    if (*end != '\0') {
      what = where + "time_us `" + excerpt(words[1]) + "` is not a whole number of microseconds";
      return false;
    }
    if (words[2] != "0" && words[2] != "1") {
      what = where + "tracked `" + excerpt(words[2]) + "` is not 0 or 1";
      return false;
    }
    s.frame = frame;
    s.time_us = time_us;
    const int tracked = words[2] == "1";
    static const char* const kComponents[4] = {"x", "y", "z", "confidence"};
    for (std::size_t j = 0; j < kJoints; ++j) {
      float* const component[4] = {&s.joints[j].x, &s.joints[j].y, &s.joints[j].z, &s.joints[j].confidence};
      for (std::size_t c = 0; c < 4; ++c) {
        const std::string& w = words[3 + 4 * j + c];
        const float v = std::strtof(w.c_str(), &end);
        const std::string name = std::string(kJointNames[j]).append(".").append(kComponents[c]);
        if (*end != '\0') {
          what = where + name + " `" + excerpt(w) + "` is not a number";
          return false;
        }
        if (!std::isfinite(v)) {
          what = where + name + " is " + (std::isnan(v) ? "NaN" : "infinite") + ": a recorded joint must be finite";
          return false;
        }
        *component[c] = v;
      }
    }
    s.tracked = tracked != 0;
    skeleton_.push_back(s);
    return true;
  });
}

bool ReplayRecording::load_truth(std::string& what) {
  // Absent: no ground truth (a Kinect's recording).
  return for_each_record(dir_ + "/truth.txt", what, [&](const std::string& line, const std::string& where) {
    std::istringstream ls(line);
    GroundTruth g;
    std::string gesture;
    int slice_end = 0;
    ls >> g.frame >> gesture >> g.gesture_object >> g.in_hand >> g.subtask_action >> g.subtask_object >> slice_end;
    const int gi = gesture_from_name(gesture.c_str());
    const auto bad_object = [&](int o) { return o < -1 || o >= static_cast<int>(objects_.size()); };
    if (!ls || gi < 0 || bad_object(g.gesture_object) || bad_object(g.in_hand) || bad_object(g.subtask_object) ||
        g.subtask_action < -1 || g.subtask_action >= static_cast<int>(kGestures)) {
      what = where +
             "expected `frame gesture gesture_object in_hand subtask_action subtask_object slice_end` with a "
             "known gesture and object indices below the `objects` of taskrec.txt";
      return false;
    }
    g.gesture = static_cast<Gesture>(gi);
    g.slice_end = slice_end != 0;
    truth_.push_back(g);
    return true;
  });
}

bool ReplayRecording::load_faults(std::string& what) {
  // Absent: none recorded (older recordings, a Kinect's).
  return for_each_record(dir_ + "/faults.txt", what, [&](const std::string& line, const std::string& where) {
    std::istringstream ls(line);
    std::string stream, key, status;
    ls >> stream >> key >> status;
    if (stream != "camera" && stream != "skeleton") {
      what = where + "`" + excerpt(stream) + "` is not a stream (camera or skeleton)";
      return false;
    }
    char* end = nullptr;
    const long long k = std::strtoll(key.c_str(), &end, 10);
    if (key.empty() || *end != '\0' || (stream == "skeleton" && k < 0)) {
      what = where + "`" + excerpt(key) + "` is not a " + (stream == "camera" ? "time in us" : "frame number");
      return false;
    }
    RecordedFault f;
    f.key = k;
    bool known = false;
    for (const HalStatus s : {HalStatus::kNoFrame, HalStatus::kDeviceLost, HalStatus::kCorrupt, HalStatus::kMissingFile,
                              HalStatus::kInvalidArgument}) {
      if (status == to_string(s)) {
        f.status = s;
        known = true;
      }
    }
    if (!known) {
      what = where + "status `" + excerpt(status) + "` is not a fault's (no_frame, device_lost, corrupt, missing_file, "
             "invalid_argument)";
      return false;
    }
    std::getline(ls >> std::ws, f.message);
    auto& list = stream == "camera" ? camera_faults_ : skeleton_faults_;
    if (!list.empty() && list.back().key >= k) {
      what = where + "not after the line before (" + stream + " faults are in time order, one per " +
             (stream == "camera" ? "cycle)" : "frame)");
      return false;
    }
    if (list.size() >= capacity::kMaxRecordedFrames) {
      what = where + "more faults than kMaxRecordedFrames";
      return false;
    }
    list.push_back(std::move(f));
    return true;
  });
}

HalStatus ReplayRecording::recorded(const RecordedFault& f) {
  std::snprintf(error_, sizeof error_, "%s", f.message.c_str());
  return fail(f.status);
}

HalStatus ReplayRecording::open() {
  depth_.clear();
  rgb_.clear();
  skeleton_.clear();
  truth_.clear();
  camera_faults_.clear();
  skeleton_faults_.clear();
  objects_.clear();
  next_ = 0;
  std::string what;
  if (!load_meta(what) || !load_index(what) || !load_skeleton(what) || !load_truth(what) || !load_faults(what)) {
    std::snprintf(error_, sizeof error_, "%s", what.c_str());
    return fail(what.find("cannot open") != std::string::npos ? HalStatus::kMissingFile : HalStatus::kCorrupt);
  }
  // The read buffer of grab(), sized once: a reopen (a replay that loops) reuses it as it is.
  const std::size_t buffer = fakenect::kMaxHeaderBytes + fakenect::kRgbBytes + 1;
  if (file_.size() != buffer) file_.assign(buffer, 0);
  return HalStatus::kOk;
}

// Simulator recordings keep the simulator's frame numbers (a dropped frame leaves a gap, as it did live);
// a Kinect's frames are numbered in order.
std::uint64_t ReplayRecording::number_of(std::size_t entry) const {
  if (source_ != "sim") return entry;
  const std::int64_t t_us = std::llround((depth_[entry].time_s - depth_[0].time_s) * 1e6);
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(t_us) / static_cast<double>(period_us_)));
}

std::vector<std::uint64_t> ReplayRecording::frame_numbers() const {
  std::vector<std::uint64_t> n(depth_.size());
  for (std::size_t k = 0; k < n.size(); ++k) n[k] = number_of(k);
  return n;
}

HalStatus ReplayRecording::grab(RgbdFrame& frame) {
  if (file_.empty()) {
    std::snprintf(error_, sizeof error_, "replay %s: grab() before a successful open()", dir_.c_str());
    return fail(HalStatus::kInvalidArgument);
  }
  if (next_ >= depth_.size()) {
    std::snprintf(error_, sizeof error_, "replay %s: end of the recording after %zu frames", dir_.c_str(),
                  depth_.size());
    return fail(HalStatus::kEndOfStream);
  }
  const Entry& d = depth_[next_];
  const std::int64_t t_us = std::llround((d.time_s - depth_[0].time_s) * 1e6);
  const bool jump = clock_ && max_gap_us_ > 0 && t_us - clock_->now_us() > max_gap_us_;
  if (clock_ && !jump && t_us > clock_->now_us() + period_us_ / 2) {
    // The live fault of this cycle when the recording has it (a vanished device stays device_lost).
    if (const RecordedFault* f = find_key(camera_faults_, clock_->now_us() - period_us_ / 2, clock_->now_us() + period_us_ / 2))
      return recorded(*f);
    std::snprintf(error_, sizeof error_, "replay %s: no frame recorded at %lld us (the next is at %lld us)",
                  dir_.c_str(), static_cast<long long>(clock_->now_us()), static_cast<long long>(t_us));
    return fail(HalStatus::kNoFrame);
  }
  const std::uint64_t number = number_of(next_);
  ++next_;
  std::snprintf(path_, sizeof path_, "%s/%s", dir_.c_str(), d.file.c_str());
  std::size_t size = 0;
  HalStatus s = read_file(path_, file_.data(), file_.size(), size, error_, sizeof error_);
  if (s != HalStatus::kOk) return fail(s);
  s = fakenect::decode_depth(file_.data(), size < file_.size() ? size : file_.size(), path_, frame.disparity, error_,
                             sizeof error_);
  if (s != HalStatus::kOk) return fail(s);
  frame.out_of_range = registered_ ? convert_depth(table_, frame.disparity, frame.depth_mm)
                                   : register_depth(model_, table_, frame.disparity, frame.depth_mm);
  frame.disparity_registered = registered_;
  frame.has_rgb = false;
  if (d.rgb >= 0) {
    std::snprintf(path_, sizeof path_, "%s/%s", dir_.c_str(), rgb_[static_cast<std::size_t>(d.rgb)].file.c_str());
    s = read_file(path_, file_.data(), file_.size(), size, error_, sizeof error_);
    if (s != HalStatus::kOk) return fail(s);
    s = fakenect::decode_rgb(file_.data(), size < file_.size() ? size : file_.size(), path_, frame.rgb, error_,
                             sizeof error_);
    if (s != HalStatus::kOk) return fail(s);
    frame.has_rgb = true;
  } else {
    std::memset(frame.rgb, 0, kPixels * 3);
  }
  frame.device_timestamp = d.timestamp;
  frame.time_us = t_us;
  frame.number = number;
  return fail(HalStatus::kOk);
}

namespace {

// The entry of `frame` in a list sorted by frame, or nullptr.
template <typename T>
const T* find_frame(const std::vector<T>& list, std::uint64_t frame) {
  std::size_t lo = 0, hi = list.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (list[mid].frame < frame) lo = mid + 1;
    else hi = mid;
  }
  return lo < list.size() && list[lo].frame == frame ? &list[lo] : nullptr;
}

}  // namespace

HalStatus ReplayRecording::read(std::uint64_t frame, Skeleton& out) {
  if (const Skeleton* s = find_frame(skeleton_, frame)) {
    out = *s;
    return HalStatus::kOk;
  }
  const auto key = static_cast<long long>(frame);
  if (const RecordedFault* f = find_key(skeleton_faults_, key, key)) return recorded(*f);
  std::snprintf(error_, sizeof error_, "%s/skeleton.txt: no skeleton for frame %llu", dir_.c_str(),
                static_cast<unsigned long long>(frame));
  return HalStatus::kNoFrame;
}

HalStatus ReplayRecording::truth(std::uint64_t frame, GroundTruth& out) {
  if (const GroundTruth* g = find_frame(truth_, frame)) {
    out = *g;
    return HalStatus::kOk;
  }
  std::snprintf(error_, sizeof error_, "%s/truth.txt: no ground truth for frame %llu", dir_.c_str(),
                static_cast<unsigned long long>(frame));
  return HalStatus::kNoFrame;
}

}  // namespace taskrec::hal

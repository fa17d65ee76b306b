#include "tools/actions/msrc12.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hal/common/excerpt.hpp"
#include "hal/common/raw_file.hpp"

namespace taskrec::tools {
namespace {

constexpr int kKinectJoints = 20;
constexpr int kColumns = 1 + 4 * kKinectJoints;
// Kinect SDK NUI_SKELETON_POSITION_* index of each of our joints, in actions::BodyJoint order.
constexpr int kKinectIndex[actions::kBodyJoints] = {11 /*HAND_RIGHT*/, 7 /*HAND_LEFT*/, 9 /*ELBOW_RIGHT*/,
                                                    5 /*ELBOW_LEFT*/, 1 /*SPINE*/};

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what) {
  std::string m = file;
  if (line > 0) m.append(":").append(std::to_string(line));
  m.append(": ").append(what);
  throw std::runtime_error(m);
}

// "P<A>_<B>_<gesture>_p<performer>": true with the two numbers. (By hand rather than std::regex, whose
// GCC 12 implementation trips -Wmaybe-uninitialized under the sanitizers.)
bool parse_name(const std::string& name, int& gesture, int& performer) {
  std::size_t k = 0;
  auto digits = [&](long& out) {
    const std::size_t start = k;
    while (k < name.size() && name[k] >= '0' && name[k] <= '9') ++k;
    if (k == start || k - start > 6) return false;
    out = std::stol(name.substr(start, k - start));
    return true;
  };
  auto literal = [&](const char* text) {
    for (const char* c = text; *c; ++c, ++k) {
      if (k >= name.size() || name[k] != *c) return false;
    }
    return true;
  };
  long a = 0, b = 0, g = 0, d = 0;
  if (!(literal("P") && digits(a) && literal("_") && digits(b) && literal("_") && digits(g) && literal("_p") &&
        digits(d) && k == name.size())) {
    return false;
  }
  gesture = static_cast<int>(g);
  performer = static_cast<int>(d);
  return true;
}

}  // namespace

namespace {

// The whole of a regular file of bounded size (a FIFO or a folder is refused, not read as empty).
std::string read_input(const std::string& path) {
  std::string text, error;
  if (hal::read_whole_file(path, hal::kMaxTextFileBytes, text, error) != hal::HalStatus::kOk)
    throw std::runtime_error(error);
  return text;
}

}  // namespace

Msrc12Sequence read_msrc12_sequence(const std::string& stem) {
  Msrc12Sequence seq;
  seq.name = std::filesystem::path(stem).filename().string();
  if (!parse_name(seq.name, seq.gesture, seq.performer)) {
    fail(stem + ".csv", 0, "not an MSRC-12 file name (P<A>_<B>_<gesture>_p<performer>)");
  }
  if (seq.gesture < 1 || seq.gesture > 12) fail(stem + ".csv", 0, "gesture id outside 1..12");

  const std::string csv = stem + ".csv";
  std::istringstream in(read_input(csv));
  std::string text;
  std::size_t line_no = 0;
  double v[kColumns];
  while (std::getline(in, text)) {
    ++line_no;
    if (text.empty() || text == "\r") continue;
    const char* p = text.c_str();
    int n = 0;
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (*p == '\0') break;
      if (n == kColumns) fail(csv, line_no, std::string("more than ").append(std::to_string(kColumns)).append(" columns"));
      char* e = nullptr;
      errno = 0;
      v[n] = std::strtod(p, &e);
      if (e == p || errno == ERANGE || !std::isfinite(v[n])) {
        fail(csv, line_no, std::string("column ").append(std::to_string(n + 1)).append(" is not a finite number"));
      }
      p = e;
      ++n;
    }
    if (n != kColumns) {
      fail(csv, line_no, std::string("expected ").append(std::to_string(kColumns)).append(" columns, found ")
                             .append(std::to_string(n)));
    }
    bool any = false;
    for (int c = 1; c < kColumns; ++c) any = any || v[c] != 0.0;
    actions::BodyPose pose;
    for (std::size_t j = 0; j < actions::kBodyJoints; ++j) {
      const double* q = &v[1 + 4 * kKinectIndex[j]];
      pose.joint[j] = {q[0], q[1], q[2]};
      // In a frame with a skeleton a joint exactly at the sensor's origin has vanished.
      pose.tracked[j] = any && !(q[0] == 0.0 && q[1] == 0.0 && q[2] == 0.0);
    }
    // The time in microseconds: a whole number a double holds exactly (2^53 us is 285 years).
    if (!(v[0] >= 0 && v[0] <= 9007199254740992.0)) fail(csv, line_no, "the time (column 1) is not in [0, 2^53] us");
    seq.poses.push_back(pose);
    seq.time_us.push_back(static_cast<std::int64_t>(v[0]));
    if (seq.time_us.size() > 1 && seq.time_us.back() < seq.time_us[seq.time_us.size() - 2]) {
      fail(csv, line_no, "time goes backwards");
    }
  }
  if (seq.poses.empty()) fail(csv, 0, "no frames");

  const std::string tags = stem + ".tagstream";
  std::istringstream tin(read_input(tags));
  line_no = 0;
  while (std::getline(tin, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    if (line_no == 1) {
      if (text.rfind("XQPCTick", 0) != 0) fail(tags, line_no, "expected the header `XQPCTick;Tag`");
      continue;
    }
    const std::size_t semi = text.find(';');
    if (semi == std::string::npos) fail(tags, line_no, "expected `<tick>;<tag>`");
    char* e = nullptr;
    errno = 0;
    const long long tick = std::strtoll(text.c_str(), &e, 10);
    if (e != text.c_str() + semi || tick < 0 || errno == ERANGE || tick > 9007199254740992LL)
      fail(tags, line_no, "the tick is not an integer in [0, 2^53]");
    const std::string tag = text.substr(semi + 1);
    const std::string expect = std::string("G").append(std::to_string(seq.gesture)).append(" ");
    if (tag.rfind(expect, 0) != 0) {
      fail(tags, line_no, std::string("tag `").append(hal::excerpt(tag)).append("` is not of gesture G").append(std::to_string(seq.gesture)));
    }
    // The upstream conversion (load_tagstream.m), in integer arithmetic.
    const long long usec = (tick * 1000 + 49875 / 2) / 49875;
    const auto it = std::lower_bound(seq.time_us.begin(), seq.time_us.end(), usec);
    std::size_t k = static_cast<std::size_t>(it - seq.time_us.begin());
    if (k == seq.time_us.size()) {
      k = seq.time_us.size() - 1;
    } else if (k > 0 && usec - seq.time_us[k - 1] < seq.time_us[k] - usec) {
      --k;
    }
    seq.action_frames.push_back(k);
  }
  if (seq.action_frames.empty()) fail(tags, 0, "no action points");
  return seq;
}

std::vector<Msrc12Sequence> read_msrc12_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) fail(dir, 0, "not a folder");
  std::vector<std::string> stems;
  for (const auto& e : fs::directory_iterator(dir)) {
    int gesture = 0, performer = 0;
    if (e.path().extension() == ".csv" && parse_name(e.path().stem().string(), gesture, performer)) {
      stems.push_back((e.path().parent_path() / e.path().stem()).string());
    }
  }
  std::sort(stems.begin(), stems.end());
  if (stems.empty()) fail(dir, 0, "no MSRC-12 sequence (P<A>_<B>_<G>_p<D>.csv)");
  std::vector<Msrc12Sequence> out;
  for (const auto& s : stems) out.push_back(read_msrc12_sequence(s));
  return out;
}

std::vector<GestureInstance> segment_instances(const std::vector<Msrc12Sequence>& sequences, std::size_t before,
                                               std::size_t after) {
  std::vector<GestureInstance> out;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const auto& a = sequences[s].action_frames;
    const std::size_t n = sequences[s].poses.size();
    for (std::size_t k = 0; k < a.size(); ++k) {
      GestureInstance g;
      g.sequence = s;
      g.gesture = sequences[s].gesture;
      g.performer = sequences[s].performer;
      g.action = a[k];
      std::size_t lo = a[k] > before ? a[k] - before : 0;
      std::size_t hi = std::min(n, a[k] + after + 1);
      if (k > 0) lo = std::max(lo, (a[k - 1] + a[k] + 1) / 2);
      if (k + 1 < a.size()) hi = std::min(hi, (a[k] + a[k + 1]) / 2 + 1);
      g.begin = lo;
      g.end = std::max(hi, lo);
      out.push_back(g);
    }
  }
  return out;
}

InstanceFeatures instance_features(const Msrc12Sequence& sequence, std::size_t begin, std::size_t end,
                                   std::size_t smoothing) {
  InstanceFeatures f;
  actions::PoseSmoother smoother;
  smoother.configure(smoothing);
  actions::MotionFeatureStream stream;
  for (std::size_t t = begin; t < end && t < sequence.poses.size(); ++t) {
    const actions::MotionFeatures m = stream.push(smoother.push(sequence.poses[t]));
    if (!m.ok()) {
      ++f.skipped;
      continue;
    }
    f.values.insert(f.values.end(), m.value.begin(), m.value.end());
    ++f.frames;
  }
  return f;
}

}  // namespace taskrec::tools

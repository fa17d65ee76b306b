#pragma once
// Helpers shared by the HAL and loop tests: temporary folders, the default configuration, short scenarios,
// the NYU frame as a fakenect folder (symlinks, never copies).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "firmware_like/io/model_config.hpp"
#include "hal/common/clocks.hpp"
#include "hal/fake/sim_kitchen.hpp"
#include "hal/replay/recording_writer.hpp"
#include "firmware_like/io/runtime_config.hpp"
#include "firmware_like/app/scenario_config.hpp"

#ifndef TASKREC_SOURCE_DIR
#error "TASKREC_SOURCE_DIR must be defined"
#endif
#ifndef TASKREC_SHARED_DATA
#define TASKREC_SHARED_DATA ""
#endif

namespace taskrec::testing {

// A fresh folder under the system's temporary folder, removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    std::string templ = (std::filesystem::temp_directory_path() / ("taskrec-" + tag + "-XXXXXX")).string();
    char* p = ::mkdtemp(templ.data());
    REQUIRE(p != nullptr);
    path = p;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

inline io::RuntimeConfig default_config() {
  io::RuntimeConfig c;
  std::string error;
  REQUIRE_MESSAGE(io::load_runtime_config(std::string(TASKREC_SOURCE_DIR) + "/config/runtime.yaml", c, error), error);
  return c;
}

// The default configuration without the perception stages: the DBN is fed the simulator's truth by
// oracle_perception. For the tests of the loop's mechanics (timing, faults, replay), which must not depend
// on how well gestures and objects are recognised.
inline io::RuntimeConfig oracle_config() {
  io::RuntimeConfig c = default_config();
  std::erase_if(c.stages, [](const io::StageSetting& s) {
    return s.name == "gestures" || s.name == "objects" || s.name == "objects_clusters" || s.name == "objects_person" ||
           s.name == "recognize" || s.name == "track" ||
           s.name == "task";
  });
  return c;
}

inline hal::sim::Scenario scenario_text(const std::string& text) {
  hal::sim::Scenario s;
  std::string error;
  REQUIRE_MESSAGE(io::scenario_from_text(text, "test.yaml", s, error), error);
  return s;
}

// About 4 s of a person: a take and release of the cup with the recognition signal before it.
inline hal::sim::Scenario short_scenario(const std::string& extra = "") {
  return scenario_text("name: short\nseed: 5\nscript: [start 10, point 10, take cup 20, release cup 20, "
                       "point 10, take tea_box 20, release tea_box 20]\n" + extra);
}

// A simulated recording written frame by frame as taskrec --record does it, with what the tests vary.
struct SimRecording {
  hal::sim::Scenario scenario = short_scenario();
  std::size_t frames = 0;
  bool with_streams = true;         // skeleton.txt and truth.txt
  std::int64_t time_offset_us = 0;  // added to every recorded time (fakenect ignores a gap from time zero)
  std::size_t stall_at = 0;         // with stall_us > 0: frames from stall_at on come stall_us later
  std::int64_t stall_us = 0;
  std::string task;                 // labels.txt from the truth with this task (none when empty)
  std::uint32_t view_every = 0;     // objects.txt every view_every-th frame (none when 0)
};

inline void record_sim(const std::string& dir, const SimRecording& r) {
  const io::RuntimeConfig config = default_config();
  hal::VirtualClock clock;
  hal::SimKitchen sim(r.scenario, config.kinect, clock, config.frame_period_us);
  REQUIRE(sim.open() == hal::HalStatus::kOk);
  hal::RecordingWriter writer;
  hal::RecordingInfo info;
  for (std::size_t k = 0; k < sim.object_count(); ++k) info.objects.push_back(sim.object_name(k));
  info.task = r.task;
  info.view_every = r.view_every;
  std::string error;
  REQUIRE_MESSAGE(writer.open(dir, info, error), error);
  hal::FrameBuffers b;
  b.allocate();
  hal::RgbdFrame f = b.view();
  for (std::size_t k = 0; k < r.frames; ++k) {
    clock.wait_until(static_cast<std::int64_t>(k) * config.frame_period_us);
    REQUIRE(sim.grab(f) == hal::HalStatus::kOk);
    hal::Skeleton sk;
    hal::GroundTruth g;
    REQUIRE(sim.read(f.number, sk) == hal::HalStatus::kOk);
    REQUIRE(sim.truth(f.number, g) == hal::HalStatus::kOk);
    f.time_us += r.time_offset_us + (r.stall_us > 0 && k >= r.stall_at ? r.stall_us : 0);
    REQUIRE_MESSAGE(writer.write(f, r.with_streams ? &sk : nullptr, r.with_streams ? &g : nullptr) == hal::HalStatus::kOk,
                    writer.last_error());
  }
  REQUIRE_MESSAGE(writer.close(), writer.last_error());
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline std::string shared_data(const std::string& rel) { return std::string(TASKREC_SHARED_DATA) + "/" + rel; }

// The NYU raw frame as a one-frame fakenect folder: symlinks to the shared files and an INDEX.txt whose
// time and timestamp are made up (the upstream recording did not keep them). false when the data is absent.
inline bool nyu_folder(const TempDir& dir) {
  const std::string depth = shared_data("nyu_fakenect_raw_frame/NYU_depth.pgm");
  const std::string color = shared_data("nyu_fakenect_raw_frame/NYU_color.ppm");
  if (!std::filesystem::exists(depth) || !std::filesystem::exists(color)) return false;
  std::filesystem::create_symlink(depth, dir.path / "d-1.000000-1000.pgm");
  std::filesystem::create_symlink(color, dir.path / "r-1.000000-1000.ppm");
  std::ofstream(dir / "INDEX.txt") << "d-1.000000-1000.pgm\nr-1.000000-1000.ppm\n";
  return true;
}

}  // namespace taskrec::testing

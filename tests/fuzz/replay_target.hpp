#pragma once
// The replay reader on a recording folder of this process: `file` holds the fuzzer's bytes, the others a
// small valid recording (one depth frame), so each target reaches the parser of its own file.
#include "firmware_like/io/runtime_config.hpp"
#include "hal/replay/replay_recording.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace taskrec::fuzz {

inline int replay_one(const std::string& file, const std::uint8_t* data, std::size_t size) {
  static const io::RuntimeConfig config = [] {
    io::RuntimeConfig c;
    std::string error;
    require(io::load_runtime_config(source("config/runtime.yaml"), c, error));
    return c;
  }();
  static const std::string index = "d-0.000000-1.pgm\nr-0.000100-1.ppm\n";
  static const std::string meta =
      "source sim\ndisparity_registered 1\nframe_period_us 33333\nobjects cutting_board apple pear knife cup boiler "
      "sugar_box tea_box coffee_box milk_container\n";
  const auto text = [](const std::string& s) { return reinterpret_cast<const std::uint8_t*>(s.data()); };
  scratch_file("rec/INDEX.txt", file == "INDEX.txt" ? data : text(index), file == "INDEX.txt" ? size : index.size());
  scratch_file("rec/taskrec.txt", file == "taskrec.txt" ? data : text(meta), file == "taskrec.txt" ? size : meta.size());
  scratch_file("rec/skeleton.txt", file == "skeleton.txt" ? data : nullptr, file == "skeleton.txt" ? size : 0);
  scratch_file("rec/truth.txt", file == "truth.txt" ? data : nullptr, file == "truth.txt" ? size : 0);
  scratch_file("rec/faults.txt", file == "faults.txt" ? data : nullptr, file == "faults.txt" ? size : 0);
  // One reader for every input (its disparity table is built once); open() starts afresh each time.
  static hal::ReplayRecording replay(scratch_dir() + "/rec", config.kinect, nullptr);
  const hal::HalStatus s = replay.open();
  if (s != hal::HalStatus::kOk) require(replay.last_error()[0] != '\0');
  return 0;
}

}  // namespace taskrec::fuzz

// The reader's start-up (the configuration, the disparity table, the frame buffer) before the first input,
// so that libFuzzer's per-input timeout measures the parsing and not the start-up.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  taskrec::fuzz::replay_one("none", nullptr, 0);
  return 0;
}

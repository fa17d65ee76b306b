// The replay reader's faults.txt (taskrec --replay DIR): ReplayRecording::open() on a recording whose
// faults.txt holds the input.
#include "tests/fuzz/replay_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::replay_one("faults.txt", data, size);
}

// The replay reader's skeleton.txt (taskrec --replay DIR): ReplayRecording::open() on a recording whose
// skeleton.txt holds the input.
#include "tests/fuzz/replay_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::replay_one("skeleton.txt", data, size);
}

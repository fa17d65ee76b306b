// The replay reader's taskrec.txt (taskrec --replay DIR): ReplayRecording::open() on a recording whose
// taskrec.txt holds the input.
#include "tests/fuzz/replay_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::replay_one("taskrec.txt", data, size);
}

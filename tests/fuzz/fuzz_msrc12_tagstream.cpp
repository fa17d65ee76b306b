// MSRC-12's skeleton .tagstream file (taskrec-train-gestures --msrc12), the other file valid.
#include "tests/fuzz/msrc12_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::msrc12_one(false, data, size);
}

// The gesture models (config/gestures.yaml; the runtime's gesture stage, taskrec-train-gestures --gestures).
#include "firmware_like/io/gesture_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::load_file<taskrec::io::GestureConfig>("gestures.yaml", data, size, taskrec::io::load_gesture_config);
}

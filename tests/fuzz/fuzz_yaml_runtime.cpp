// config/runtime.yaml's reader (taskrec --config, every tool that loads the runtime configuration).
#include "firmware_like/io/runtime_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::load_file<taskrec::io::RuntimeConfig>("runtime.yaml", data, size, taskrec::io::load_runtime_config);
}

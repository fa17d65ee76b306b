// The task model file (config/kitchen.yaml; taskrec-dbn --model, the runtime's model).
#include "firmware_like/io/model_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return taskrec::fuzz::load_file<taskrec::io::ModelConfig>("model.yaml", data, size, taskrec::io::load_model_config);
}

// The object recogniser's model (config/objects_svm.yaml; the runtime, taskrec-perceive --model).
#include <memory>

#include "algo/objects/recognizer.hpp"
#include "firmware_like/io/objects_model_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = taskrec::fuzz::scratch_file("objects_svm.yaml", data, size);
  taskrec::objects::ObjectModel model;
  std::string error;
  if (!taskrec::io::load_objects_model(path, model, error)) {
    taskrec::fuzz::require(!error.empty());
    return 0;
  }
  // A model the reader accepts must configure the recogniser, as the runtime and taskrec-perceive do next.
  static const auto recognizer = std::make_unique<taskrec::objects::ObjectRecognizer>();
  recognizer->configure(model);
  return 0;
}

// Breakfast's per-video frame labels (taskrec-dbn import breakfast): one groundTruth/*.txt file.
#include <sstream>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/corpus/corpus.hpp"
#include "tools/corpus/importers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  taskrec::fuzz::scratch_file("bf/groundTruth/P01_cam01_P01_tea.txt", data, size);
  std::ostringstream report;
  try {
    taskrec::corpus::import_breakfast(taskrec::fuzz::scratch_dir() + "/bf", report);
  } catch (const taskrec::corpus::CorpusError& e) {
    taskrec::fuzz::require(e.what()[0] != '\0');
  }
  return 0;
}

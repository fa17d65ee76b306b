// EGTEA Gaze+'s action_labels.csv (taskrec-dbn import egtea).
#include <sstream>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/corpus/corpus.hpp"
#include "tools/corpus/importers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  taskrec::fuzz::scratch_file("eg/action_labels.csv", data, size);
  std::ostringstream report;
  try {
    taskrec::corpus::import_egtea(taskrec::fuzz::scratch_dir() + "/eg", report);
  } catch (const taskrec::corpus::CorpusError& e) {
    taskrec::fuzz::require(e.what()[0] != '\0');
  }
  return 0;
}

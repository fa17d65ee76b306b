// The corpus CSV (taskrec-dbn train/eval --corpus): read_corpus, the function read_corpus_file calls.
#include <sstream>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/corpus/corpus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    taskrec::corpus::read_corpus(in, "fuzz.csv");
  } catch (const taskrec::corpus::CorpusError& e) {
    taskrec::fuzz::require(e.what()[0] != '\0');
  }
  return 0;
}

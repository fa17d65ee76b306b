// A groundTruth.tar.gz as the importers read it: inflated in memory within a bound, then the tar entries,
// each header's size checked against the bytes that follow (read_tar_gz's two steps).
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/corpus/corpus.hpp"
#include "tools/corpus/targz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    // Inflated at most 64 MiB here (the tool's bound is 1 GiB) so that one input stays fast.
    const std::string tar = taskrec::corpus::gunzip(bytes, "fuzz.tar.gz", std::size_t{64} << 20);
    taskrec::corpus::parse_tar(tar, "fuzz.tar.gz");
  } catch (const taskrec::corpus::CorpusError& e) {
    taskrec::fuzz::require(e.what()[0] != '\0');
  }
  // The tar reader alone on the raw bytes (most fuzzed inputs are not gzip).
  try {
    taskrec::corpus::parse_tar(bytes, "fuzz.tar");
  } catch (const taskrec::corpus::CorpusError& e) {
    taskrec::fuzz::require(e.what()[0] != '\0');
  }
  return 0;
}

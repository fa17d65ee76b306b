// 50 Salads' frame labels and label list (taskrec-dbn import 50salads): the input is groundTruth/rgb-01-1.txt,
// and, after a line `%%`, mapping.txt (the allowed labels).
#include <sstream>
#include <string_view>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/corpus/corpus.hpp"
#include "tools/corpus/importers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string_view> parts = taskrec::fuzz::split_parts(in, 2);
  namespace fz = taskrec::fuzz;
  fz::scratch_file("fs/groundTruth/rgb-01-1.txt", parts[0]);
  const std::string mapping = fz::scratch_dir() + "/fs/mapping.txt";
  if (parts.size() > 1) fz::scratch_file("fs/mapping.txt", parts[1]);
  else std::filesystem::remove(mapping);
  std::ostringstream report;
  try {
    taskrec::corpus::import_50salads(fz::scratch_dir() + "/fs", report);
  } catch (const taskrec::corpus::CorpusError& e) {
    fz::require(e.what()[0] != '\0');
  }
  return 0;
}

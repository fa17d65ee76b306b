// EPIC-KITCHENS-100's class lists and RULSTM segment lists (taskrec-dbn import epic): the input is, in
// parts separated by lines `%%`, EPIC_100_verb_classes.csv, EPIC_100_noun_classes.csv,
// rulstm_ek100/training.csv and rulstm_ek100/validation.csv (a missing part is an empty file).
#include <sstream>
#include <string_view>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/corpus/corpus.hpp"
#include "tools/corpus/importers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = taskrec::fuzz;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string_view> parts = fz::split_parts(in, 4);
  static const char* const kFiles[4] = {"ep/EPIC_100_verb_classes.csv", "ep/EPIC_100_noun_classes.csv",
                                        "ep/rulstm_ek100/training.csv", "ep/rulstm_ek100/validation.csv"};
  for (std::size_t k = 0; k < 4; ++k) fz::scratch_file(kFiles[k], k < parts.size() ? parts[k] : std::string_view());
  std::ostringstream report;
  try {
    taskrec::corpus::import_epic(fz::scratch_dir() + "/ep", report);
  } catch (const taskrec::corpus::CorpusError& e) {
    fz::require(e.what()[0] != '\0');
  }
  return 0;
}

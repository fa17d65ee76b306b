#pragma once
// MSRC-12 (taskrec-train-gestures --msrc12): read_msrc12_sequence on a recording whose .csv or .tagstream
// holds the fuzzer's input and whose other file is a small valid one.
#include <stdexcept>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/actions/msrc12.hpp"

namespace taskrec::fuzz {

inline int msrc12_one(bool csv, const std::uint8_t* data, std::size_t size) {
  static const std::string valid_csv = [] {
    std::string row, text;
    for (int f = 0; f < 3; ++f) {
      row = std::to_string(f * 33333);
      for (int j = 0; j < 20; ++j) row += " 0.1 0.2 2.0 1";
      text += row + "\n";
    }
    return text;
  }();
  static const std::string valid_tags = "XQPCTick;Tag\n1000;G1 Start system\n";
  const auto bytes = [](const std::string& s) { return reinterpret_cast<const std::uint8_t*>(s.data()); };
  scratch_file("msrc/P1_1_1_p19.csv", csv ? data : bytes(valid_csv), csv ? size : valid_csv.size());
  scratch_file("msrc/P1_1_1_p19.tagstream", csv ? bytes(valid_tags) : data, csv ? valid_tags.size() : size);
  try {
    tools::read_msrc12_sequence(scratch_dir() + "/msrc/P1_1_1_p19");
  } catch (const std::runtime_error& e) {
    require(e.what()[0] != '\0');
  }
  return 0;
}

}  // namespace taskrec::fuzz

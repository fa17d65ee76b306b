#pragma once
// Hand-made MSRC-12 files for the reader and tool tests: a temporary folder with one sequence, and csv lines.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace taskrec::testing {

// A temporary folder holding one sequence P1_1_3_p07 with the given csv lines and two action points.
struct TempSequence {
  std::filesystem::path dir;
  std::string stem;
  explicit TempSequence(const std::string& csv, const std::string& tags = "") {
    // Unique across processes (ctest -j, several build folders) and across objects of one process.
    dir = std::filesystem::temp_directory_path() / std::string("taskrec_msrc12_")
                                                       .append(std::to_string(::getpid()))
                                                       .append("_")
                                                       .append(std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(dir);
    stem = (dir / "P1_1_3_p07").string();
    std::ofstream(stem + ".csv") << csv;
    std::ofstream(stem + ".tagstream")
        << (tags.empty() ? std::string("XQPCTick;Tag\n49875;G3  Push right\n99750;G3  Push right\n") : tags);
  }
  TempSequence(const TempSequence&) = delete;
  TempSequence& operator=(const TempSequence&) = delete;
  ~TempSequence() { std::filesystem::remove_all(dir); }
};

// One csv line: time, then 20 joints; joint j at (j/10, 1 + j/100, 2) unless `zero_joint` names one.
inline std::string line(long long t_us, int zero_joint = -1, const std::string& replace_x = "") {
  std::string s = std::to_string(t_us);
  for (int j = 0; j < 20; ++j) {
    if (j == zero_joint) {
      s.append(" 0 0 0 1");
      continue;
    }
    s.append(" ").append(replace_x.empty() || j != 11 ? std::to_string(j / 10.0) : replace_x);
    s.append(" ").append(std::to_string(1 + j / 100.0)).append(" 2 1");
  }
  return s.append("\n");
}

}  // namespace taskrec::testing

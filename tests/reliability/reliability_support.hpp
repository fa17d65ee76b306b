#pragma once
// Running a tool as a hostile user would: its exit status and its stderr, under a time limit so that a
// hang fails the test instead of stalling the suite; and small input files written by hand.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/temp_path.hpp"

namespace taskrec::testing {

struct ToolRun {
  int status = -1;  // the exit status; 124 when the time limit ended it
  std::string out, err;
};

inline std::string bin(const std::string& tool) { return std::string(TASKREC_BIN_DIR) + "/" + tool; }

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Runs `tool args...` (each argument single-quoted) with at most `seconds` of wall time.
inline ToolRun run_tool(const std::string& tool, const std::vector<std::string>& args, int seconds = 30) {
  static int counter = 0;
  const std::string base = temp_path("run" + std::to_string(counter++)).string();
  std::string cmd = "timeout " + std::to_string(seconds) + " '" + bin(tool) + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " > '" + base + ".out' 2> '" + base + ".err' < /dev/null";
  const int raw = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_all(base + ".out");
  r.err = read_all(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return r;
}

// The number of lines of a text.
inline std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace taskrec::testing

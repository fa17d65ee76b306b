#pragma once
// Helpers of the corpus tests: a scratch directory per test, file writing, running taskrec-dbn in-process.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/dbn/dbn_cli.hpp"

namespace taskrec::test {

struct Scratch {
  std::filesystem::path dir;
  explicit Scratch(const std::string& name) {
    dir = std::filesystem::temp_directory_path() / ("taskrec_corpus_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string path(const std::string& rel) const { return (dir / rel).string(); }
  std::string write(const std::string& rel, const std::string& text) const {
    const std::filesystem::path p = dir / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
};

struct Run {
  int status = 0;
  std::string out, err;
};

inline Run run(const std::vector<std::string>& args, const std::string& input = "") {
  std::istringstream in(input);
  std::ostringstream out, err;
  Run r;
  r.status = tools::dbn_main(args, in, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

inline std::string shared_data() {
#ifdef TASKREC_SHARED_DATA
  return TASKREC_SHARED_DATA;
#else
  return "";
#endif
}

}  // namespace taskrec::test

#pragma once
// A path in the temporary folder that no other test process uses: ctest runs test cases of one executable
// in parallel processes, so fixed names would race.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace taskrec::testing {

inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         std::string("taskrec_").append(std::to_string(::getpid())).append("_").append(name);
}

}  // namespace taskrec::testing

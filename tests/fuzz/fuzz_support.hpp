#pragma once
// Shared by the libFuzzer targets: each calls the very function its tool calls. Readers that take a path
// get the input as a file in a folder of this process (the same regular-file checks then run too).
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#ifndef TASKREC_SOURCE_DIR
#define TASKREC_SOURCE_DIR "."
#endif

namespace taskrec::fuzz {

// A property the parser must keep: a failure is a finding (libFuzzer reports the abort as a crash).
inline void require(bool ok) {
  if (!ok) std::abort();
}

// A folder of this process for the target's files, created once.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("taskrec_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

// Writes the input to `name` inside scratch_dir() (sub-folders created the first time) and returns the path.
// Plain POSIX calls: the target writes a file per input, so the write is part of every run's cost.
inline std::string scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static std::set<std::string> made;  // the sub-folders created so far
  const std::filesystem::path p = std::filesystem::path(scratch_dir()) / name;
  if (made.insert(p.parent_path().string()).second) std::filesystem::create_directories(p.parent_path());
  const std::string path = p.string();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  require(fd >= 0);
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd, data + done, size - done);
    require(n > 0);
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return path;
}

inline std::string scratch_file(const std::string& name, std::string_view text) {
  return scratch_file(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// The input cut at each line `%%` into at most `max_parts` parts (the last keeps the rest): one input
// holds the several files a reader needs.
inline std::vector<std::string_view> split_parts(std::string_view in, std::size_t max_parts) {
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const std::size_t at = in.find("\n%%\n");
    if (at == std::string_view::npos) break;
    parts.push_back(in.substr(0, at + 1));
    in.remove_prefix(at + 4);
  }
  parts.push_back(in);
  return parts;
}

inline std::string source(const std::string& rel) { return std::string(TASKREC_SOURCE_DIR) + "/" + rel; }

// The input as the file `name`, read by `load(path, out, error)`: a refusal must say why.
template <typename Out, typename Load>
int load_file(const std::string& name, const std::uint8_t* data, std::size_t size, Load load) {
  const std::string path = scratch_file(name, data, size);
  Out out;
  std::string error;
  if (!load(path, out, error)) require(!error.empty());
  return 0;
}

}  // namespace taskrec::fuzz

#pragma once
// Which runtime configuration a run reads, first found wins:
//   1. --config FILE,
//   2. $TASKREC_CONFIG,
//   3. /etc/taskrec/runtime.yaml (the Debian package's conffile, the owner's edits),
//   4. P/share/taskrec/runtime.yaml, P being the folder above the executable's bin/ (an install prefix, or
//      an unpacked package's root),
//   5. config/runtime.yaml of the source tree the binary was built from (a build-tree binary).
// Steps 1 and 2 are taken as given, even when the file is missing, so that a wrong path is an error naming
// it rather than a silent fall-through. Paths inside a configuration resolve relative to its own folder.
#include <string>

namespace taskrec::app {

struct ConfigChoice {
  std::string path;
  const char* source = "";  // "--config", "TASKREC_CONFIG", "/etc/taskrec", "install prefix", "source tree"
};

// `exists` tells whether a path is a regular file; `executable` is the running binary's path (from
// /proc/self/exe), `source_dir` the source tree's root.
ConfigChoice find_runtime_config(const std::string& option, const char* environment, const std::string& executable,
                                 const std::string& source_dir, bool (*exists)(const std::string&));

// The running binary's path, or "" when /proc/self/exe cannot be read.
std::string executable_path();
// A regular file (not a folder, FIFO or device) that stat() can see.
bool is_regular_file(const std::string& path);

}  // namespace taskrec::app

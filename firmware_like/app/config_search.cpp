#include "firmware_like/app/config_search.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>

namespace taskrec::app {
namespace {

// The folder of `path` ("" for a bare name).
std::string parent(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

}  // namespace

ConfigChoice find_runtime_config(const std::string& option, const char* environment, const std::string& executable,
                                 const std::string& source_dir, bool (*exists)(const std::string&)) {
  if (!option.empty()) return {option, "--config"};
  if (environment != nullptr && environment[0] != '\0') return {environment, "TASKREC_CONFIG"};
  const std::string etc = "/etc/taskrec/runtime.yaml";
  if (exists(etc)) return {etc, "/etc/taskrec"};
  const std::string bin = parent(executable);
  if (!bin.empty()) {
    const std::string share = parent(bin) + "/share/taskrec/runtime.yaml";
    if (exists(share)) return {share, "install prefix"};
  }
  return {source_dir + "/config/runtime.yaml", "source tree"};
}

std::string executable_path() {
  char buffer[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) return {};
  return std::string(buffer, static_cast<std::size_t>(n));
}

bool is_regular_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace taskrec::app

#include "firmware_like/app/run_plots.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <string>

#include "firmware_like/app/config_search.hpp"

extern char** environ;

namespace taskrec::app {

namespace {

// The folder of the running executable: taskrec-plot is built and installed next to it (bin/).
std::string own_folder() {
  const std::string p = executable_path();
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

}  // namespace

std::string plot_tool() { return own_folder() + "/taskrec-plot"; }

bool write_plots(const std::string& events_path, const std::string& out_dir, std::vector<std::string>& written,
                 std::string& error) {
  const std::string tool = plot_tool();
  if (::access(tool.c_str(), X_OK) != 0) {
    error = tool + ": not found (taskrec-plot draws the plots of --out; build it with the project)";
    return false;
  }
  int out[2];
  if (::pipe(out) != 0) {
    error = std::string("taskrec-plot: cannot create a pipe: ") + std::strerror(errno);
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::string a0 = tool, a1 = events_path, a2 = "--out", a3 = out_dir;
  char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, tool.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  if (rc != 0) {
    ::close(out[0]);
    error = tool + ": cannot start: " + std::strerror(rc);
    return false;
  }
  // Its report: a summary line, then "  PATH" per file written.
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    error = tool + " " + events_path + ": failed (exit status " +
            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "; its message is above)";
    return false;
  }
  written.clear();
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (line.rfind("  ", 0) == 0) written.push_back(line.substr(2));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return true;
}

}  // namespace taskrec::app

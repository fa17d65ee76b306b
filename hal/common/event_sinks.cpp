#include "hal/common/event_sinks.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace taskrec::hal {

FdEventSink::~FdEventSink() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

bool FdEventSink::open(const std::string& path, std::string& error) {
  if (path == "-") {
    fd_ = STDOUT_FILENO;
    owned_ = false;
    return true;
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error = std::string("cannot write the events file ").append(path).append(": ").append(std::strerror(errno));
    return false;
  }
  owned_ = true;
  return true;
}

bool FdEventSink::write_line(std::string_view line) {
  if (fd_ < 0) return false;
  char newline = '\n';
  iovec parts[2] = {{const_cast<char*>(line.data()), line.size()}, {&newline, 1}};
  std::size_t total = line.size() + 1, done = 0;
  while (done < total) {
    const ssize_t n = ::writev(fd_, parts, 2);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
    if (done < total) {  // a short write: finish the rest plainly
      std::size_t off = done;
      while (off < total) {
        const char* p = off < line.size() ? line.data() + off : &newline;
        const std::size_t len = off < line.size() ? line.size() - off : 1;
        const ssize_t m = ::write(fd_, p, len);
        if (m < 0) {
          if (errno == EINTR) continue;
          return false;
        }
        off += static_cast<std::size_t>(m);
      }
      done = total;
    }
  }
  return true;
}

bool FdEventSink::flush() { return fd_ >= 0; }

bool MemoryEventSink::write_line(std::string_view line) {
  if (text_.size() + line.size() + 1 > text_.capacity()) {
    ++refused_;
    return false;
  }
  text_.append(line);
  text_.push_back('\n');
  ++lines_;
  return true;
}

}  // namespace taskrec::hal

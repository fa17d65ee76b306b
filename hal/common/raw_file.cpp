#include "hal/common/raw_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace taskrec::hal {

int open_regular_file(const char* path, std::size_t max_bytes, std::size_t& size, HalStatus& status, char* error,
                      std::size_t error_capacity) {
  size = 0;
  // O_NONBLOCK: opening a FIFO without a writer, or a device, returns at once instead of waiting.
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    std::snprintf(error, error_capacity, "%s: cannot open file: %s", path, std::strerror(e));
    status = e == ENOENT ? HalStatus::kMissingFile : HalStatus::kCorrupt;
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    std::snprintf(error, error_capacity, "%s: cannot stat: %s", path, std::strerror(errno));
    ::close(fd);
    status = HalStatus::kCorrupt;
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    std::snprintf(error, error_capacity, "%s: is %s, not a regular file", path, kind);
    ::close(fd);
    status = HalStatus::kCorrupt;
    return -1;
  }
  if (st.st_size < 0 || static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    std::snprintf(error, error_capacity, "%s: %lld bytes, more than the %zu this reader accepts", path,
                  static_cast<long long>(st.st_size), max_bytes);
    ::close(fd);
    status = HalStatus::kCorrupt;
    return -1;
  }
  // A regular file never blocks; blocking mode back, so read() has its ordinary meaning.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  size = static_cast<std::size_t>(st.st_size);
  status = HalStatus::kOk;
  return fd;
}

namespace {

// Reads `want` bytes; false when the file ends early or a read fails.
bool read_all(int fd, std::uint8_t* buffer, std::size_t want, std::size_t& got) {
  got = 0;
  while (got < want) {
    const ssize_t n = ::read(fd, buffer + got, want - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    got += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

HalStatus read_file(const char* path, std::uint8_t* buffer, std::size_t capacity, std::size_t& size,
                    char* error, std::size_t error_capacity) {
  HalStatus status = HalStatus::kOk;
  // Any length is reported (the caller compares it with what it expects); only `capacity` bytes are read.
  const int fd = open_regular_file(path, ~std::size_t{0} >> 1, size, status, error, error_capacity);
  if (fd < 0) return status;
  const std::size_t want = size < capacity ? size : capacity;
  std::size_t got = 0;
  if (!read_all(fd, buffer, want, got)) {
    std::snprintf(error, error_capacity, "%s: read failed after %zu of %zu bytes", path, got, want);
    ::close(fd);
    return HalStatus::kCorrupt;
  }
  ::close(fd);
  return HalStatus::kOk;
}

HalStatus read_whole_file(const std::string& path, std::size_t max_bytes, std::string& text, std::string& error) {
  char message[512];
  std::size_t size = 0;
  HalStatus status = HalStatus::kOk;
  text.clear();
  const int fd = open_regular_file(path.c_str(), max_bytes, size, status, message, sizeof message);
  if (fd < 0) {
    error = message;
    return status;
  }
  text.resize(size);
  std::size_t got = 0;
  const bool ok = read_all(fd, reinterpret_cast<std::uint8_t*>(text.data()), size, got);
  ::close(fd);
  if (!ok) {
    text.clear();
    std::snprintf(message, sizeof message, "%s: read failed after %zu of %zu bytes", path.c_str(), got, size);
    error = message;
    return HalStatus::kCorrupt;
  }
  return HalStatus::kOk;
}

bool append_all(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

HalStatus write_file(const char* path, const void* const* parts, const std::size_t* sizes, std::size_t n_parts,
                     char* error, std::size_t error_capacity) {
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    std::snprintf(error, error_capacity, "cannot create %s: %s", path, std::strerror(errno));
    return HalStatus::kCorrupt;
  }
  for (std::size_t k = 0; k < n_parts; ++k) {
    if (!append_all(fd, parts[k], sizes[k])) {
      std::snprintf(error, error_capacity, "cannot write %s: %s", path, std::strerror(errno));
      ::close(fd);
      return HalStatus::kCorrupt;
    }
  }
  ::close(fd);
  return HalStatus::kOk;
}

}  // namespace taskrec::hal

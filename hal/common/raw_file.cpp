#include "hal/common/raw_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace taskrec::hal {

HalStatus read_file(const char* path, std::uint8_t* buffer, std::size_t capacity, std::size_t& size,
                    char* error, std::size_t error_capacity) {
  size = 0;
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    std::snprintf(error, error_capacity, "%s: %s", path, std::strerror(e));
    return e == ENOENT ? HalStatus::kMissingFile : HalStatus::kCorrupt;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    std::snprintf(error, error_capacity, "%s: cannot stat: %s", path, std::strerror(errno));
    ::close(fd);
    return HalStatus::kCorrupt;
  }
  size = static_cast<std::size_t>(st.st_size);
  std::size_t want = size < capacity ? size : capacity, got = 0;
  while (got < want) {
    const ssize_t n = ::read(fd, buffer + got, want - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      std::snprintf(error, error_capacity, "%s: read failed after %zu of %zu bytes", path, got, want);
      ::close(fd);
      return HalStatus::kCorrupt;
    }
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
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

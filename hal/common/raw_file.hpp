#pragma once
// Whole-file reads and writes through POSIX calls into the caller's buffers: no stdio, no heap, so the
// replay and the recorder can run inside the loop. Every read opens with O_NONBLOCK and checks that the
// path is a regular file first, so a FIFO, a device or a directory is refused instead of blocking open().
#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/status.hpp"

namespace taskrec::hal {

// Opens `path` for reading and checks that it is a regular file of at most `max_bytes`. Returns the
// descriptor (the caller closes it) with `size` its length, or -1 with `status` kMissingFile (absent) or
// kCorrupt (not regular, too large, unreadable) and `error` (of `error_capacity` bytes) naming the file.
int open_regular_file(const char* path, std::size_t max_bytes, std::size_t& size, HalStatus& status, char* error,
                      std::size_t error_capacity);
// Reads at most `capacity` bytes of `path` into `buffer`; `size` is the file's length (which may exceed
// capacity: the caller decides). kMissingFile when absent, kCorrupt when unreadable or not a regular file;
// `error` (of `error_capacity` bytes) names the file.
HalStatus read_file(const char* path, std::uint8_t* buffer, std::size_t capacity, std::size_t& size,
                    char* error, std::size_t error_capacity);
// Start-up and host code: the whole of a regular file of at most `max_bytes` into `text`; `error` names
// the file. This allocates, so it never runs inside the loop's cycle.
HalStatus read_whole_file(const std::string& path, std::size_t max_bytes, std::string& text, std::string& error);
// Writes the parts of a file in order (creating or truncating it).
HalStatus write_file(const char* path, const void* const* parts, const std::size_t* sizes, std::size_t n_parts,
                     char* error, std::size_t error_capacity);
// Appends bytes to an open descriptor.
bool append_all(int fd, const void* data, std::size_t size);

// The bound on a text file read whole at start-up (configurations, models, recording metadata, tool inputs).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{256} << 20;

}  // namespace taskrec::hal

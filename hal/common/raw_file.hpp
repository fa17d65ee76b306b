#pragma once
// Whole-file reads and writes through POSIX calls into the caller's buffers: no stdio, no heap, so the
// replay and the recorder can run inside the loop.
#include <cstddef>
#include <cstdint>

#include "hal/status.hpp"

namespace taskrec::hal {

// Reads at most `capacity` bytes of `path` into `buffer`; `size` is the file's length (which may exceed
// capacity: the caller decides). kMissingFile when absent, kCorrupt when unreadable; `error` (of
// `error_capacity` bytes) names the file.
HalStatus read_file(const char* path, std::uint8_t* buffer, std::size_t capacity, std::size_t& size,
                    char* error, std::size_t error_capacity);
// Writes the parts of a file in order (creating or truncating it).
HalStatus write_file(const char* path, const void* const* parts, const std::size_t* sizes, std::size_t n_parts,
                     char* error, std::size_t error_capacity);
// Appends bytes to an open descriptor.
bool append_all(int fd, const void* data, std::size_t size);

}  // namespace taskrec::hal

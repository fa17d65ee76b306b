#pragma once
// Counts every heap allocation of the process: firmware_like/alloc_counter.cpp replaces the global
// operator new. Linked into the runtime, the benchmarks and the allocation tests, which read the count
// before and after the code that must not allocate.
#include <cstddef>

namespace taskrec {

std::size_t allocation_count();

}  // namespace taskrec

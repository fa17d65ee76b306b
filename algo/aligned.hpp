#pragma once
// Cache-line aligned storage for the arrays the DBN step streams with AVX-512: a 64-byte vector load from
// an address that is not a multiple of 64 touches two cache lines. std::vector's default allocator only
// guarantees 16 bytes (glibc puts large blocks at 16 past a page boundary), so every 64-byte load of the
// listed masses and of the prediction split in two (measured on |T| = 64, |S| = 2048 in single precision:
// see docs/benchmarks.md). Allocates only where a std::vector would (at construction).
#include <cstddef>
#include <new>
#include <vector>

namespace taskrec {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
struct CacheAligned {
  using value_type = T;
  CacheAligned() = default;
  template <class U>
  CacheAligned(const CacheAligned<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{kCacheLine}));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{kCacheLine}); }
  template <class U>
  bool operator==(const CacheAligned<U>&) const { return true; }
};

template <class T>
using AlignedVector = std::vector<T, CacheAligned<T>>;

}  // namespace taskrec

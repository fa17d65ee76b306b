#pragma once
// Fixed-capacity containers with the capacity in the type (in the manner of ETL's etl::vector and
// etl::circular_buffer): storage inside the object, no allocation ever, and a push that does not fit
// returns false so that the caller counts it as a fault instead of losing it silently.
#include <array>
#include <cstddef>
#include <cstdint>

namespace taskrec {

template <class T, std::size_t N>
class StaticVector {
 public:
  static constexpr std::size_t kCapacity = N;
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }
  static constexpr std::size_t capacity() { return N; }
  void clear() { size_ = 0; }
  // false (nothing stored) when full.
  bool push_back(const T& v) {
    if (size_ == N) return false;
    data_[size_++] = v;
    return true;
  }
  // The next free element, value-initialised and counted; null when full.
  T* emplace_back() {
    if (size_ == N) return nullptr;
    data_[size_] = T{};
    return &data_[size_++];
  }
  T& operator[](std::size_t k) { return data_[k]; }
  const T& operator[](std::size_t k) const { return data_[k]; }
  T* begin() { return data_.data(); }
  T* end() { return data_.data() + size_; }
  const T* begin() const { return data_.data(); }
  const T* end() const { return data_.data() + size_; }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

// The last N values of a sequence indexed by a frame number (or any increasing counter): `at(k)` is the
// value stored for k while k is among the last N stored, else null. Storing k again overwrites it.
template <class T, std::size_t N>
class Ring {
 public:
  static constexpr std::size_t kCapacity = N;
  static constexpr std::size_t capacity() { return N; }
  // The slot of index `k`, claimed for it (its old content, of k - N or older, is dropped).
  T& put(std::uint64_t k) {
    Slot& s = slots_[k % N];
    if (s.index != k) {
      s.index = k;
      s.value = T{};
    }
    return s.value;
  }
  T* at(std::uint64_t k) {
    Slot& s = slots_[k % N];
    return s.index == k ? &s.value : nullptr;
  }
  const T* at(std::uint64_t k) const {
    const Slot& s = slots_[k % N];
    return s.index == k ? &s.value : nullptr;
  }
  void clear() {
    for (auto& s : slots_) s.index = kEmpty;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  struct Slot {
    std::uint64_t index = kEmpty;
    T value{};
  };
  std::array<Slot, N> slots_{};
};

}  // namespace taskrec

#pragma once
// A fixed-capacity hash from voxel coordinates to an index, for the voxel grid and the clustering.
// Open addressing with linear probing; the storage is allocated once, at construction. A new frame costs
// nothing to clear: every slot carries the number of the frame that wrote it, and a slot of an older frame
// reads as empty.
#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <vector>

namespace taskrec::objects {

// Voxel coordinates packed into 63 bits, 21 per axis (the grid is at most 2^21 voxels along each axis).
inline constexpr int kVoxelAxisBits = 21;
inline constexpr std::uint32_t kVoxelAxisLimit = std::uint32_t{1} << kVoxelAxisBits;

constexpr std::uint64_t voxel_key(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz) {
  return (std::uint64_t{ix} << (2 * kVoxelAxisBits)) | (std::uint64_t{iy} << kVoxelAxisBits) | std::uint64_t{iz};
}

// Neighbouring voxels share cache lines: a 4x4x4 block of voxels owns 64 consecutive slots, placed by
// Fibonacci hashing of the block's coordinates (the top 64 - `shift` bits select the block). Voxels of a
// surface visited in image order, and the neighbours the clustering looks up, then mostly hit the cache; a
// plain hash of each voxel scattered them over megabytes and the voxel grid stalled on memory.
inline std::size_t block_home(std::uint64_t key, int shift, std::size_t mask) {
  constexpr std::uint64_t axis = (std::uint64_t{1} << kVoxelAxisBits) - 1;
  const std::uint64_t x = key >> (2 * kVoxelAxisBits), y = (key >> kVoxelAxisBits) & axis, z = key & axis;
  const std::uint64_t block = voxel_key(static_cast<std::uint32_t>(x >> 2), static_cast<std::uint32_t>(y >> 2),
                                        static_cast<std::uint32_t>(z >> 2));
  const std::uint64_t local = ((z & 3) << 4) | ((y & 3) << 2) | (x & 3);
  return static_cast<std::size_t>((((block * 0x9E3779B97F4A7C15ull) >> shift) << 6) | local) & mask;
}

class VoxelHash {
 public:
  static constexpr std::uint32_t kMissing = 0xffffffffu;

  // kBlocks: a 4x4x4 block of voxels owns 64 consecutive slots, for lookups in scan order (the voxel grid
  // fed an organised cloud row by row). kScattered: every voxel hashed on its own, so that a lookup of an
  // empty neighbour ends at once on an empty slot (the clustering, where most neighbours are empty).
  enum class Layout { kBlocks, kScattered };

  // `slots` must be a power of two, at least 64.
  VoxelHash(std::size_t slots, Layout layout) : slots_(slots), mask_(slots - 1), layout_(layout) {
    shift_ = layout == Layout::kBlocks ? 64 + 6 : 64;  // the top bits select a block or a slot
    for (std::size_t s = slots; s > 1; s >>= 1) --shift_;
  }

  // Forgets every entry, in O(1).
  void clear() {
    ++frame_;
    if (frame_ == 0) {  // the counter wrapped: old stamps could match again
      for (Slot& s : slots_) s.frame = 0;
      frame_ = 1;
    }
    size_ = 0;
  }

  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.frame != frame_) return kMissing;
      if (s.key == key) return s.value;
    }
  }

  // The value stored for `key`, or `value` stored now; kMissing when the table is full (half the slots:
  // the capacity is half the slots so that probes stay short).
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t value, bool& inserted) {
    inserted = false;
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.frame != frame_) {
        if (2 * size_ >= slots_.size()) return kMissing;
        s.frame = frame_;
        s.key = key;
        s.value = value;
        ++size_;
        inserted = true;
        return value;
      }
      if (s.key == key) return s.value;
    }
  }

  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t value = 0;
    std::uint32_t frame = 0;
  };
  std::size_t home(std::uint64_t key) const {
    if (layout_ == Layout::kScattered) return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
    return block_home(key, shift_, mask_);
  }

  std::vector<Slot> slots_;
  std::size_t mask_;
  Layout layout_;
  int shift_ = 64;
  std::uint32_t frame_ = 0;
  std::size_t size_ = 0;
};

// The same map for one frame's few thousand voxels (the organised path's voxels above the table), in
// 4-byte slots: a slot holds only the voxel's index, and its key is read from the caller's array of keys
// by index. A new frame writes every slot empty (2^15 slots: 128 KB), which also brings the table into
// the cache, where the stamped 16-byte slots of VoxelHash (512 KB for as many) were mostly cold misses.
class CompactVoxelHash {
 public:
  static constexpr std::uint32_t kMissing = 0xffffffffu;

  // `slots` must be a power of two, at least 64. Voxels laid out in 4x4x4 blocks, as VoxelHash::kBlocks.
  explicit CompactVoxelHash(std::size_t slots) : slots_(slots, kMissing), mask_(slots - 1) {
    shift_ = 64 + 6;
    for (std::size_t s = slots; s > 1; s >>= 1) --shift_;
  }

  // Forgets every entry; `keys[i]` is the key of index i from now on (the caller writes it when
  // find_or_insert() inserts i, before the next lookup).
  void clear(const std::uint64_t* keys) {
    std::fill(slots_.begin(), slots_.end(), kMissing);
    keys_ = keys;
    size_ = 0;
  }

  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t i = block_home(key, shift_, mask_);; i = (i + 1) & mask_) {
      const std::uint32_t v = slots_[i];
      if (v == kMissing || keys_[v] == key) return v;
    }
  }

  // As VoxelHash::find_or_insert (full at half the slots); on insertion keys[value] must become `key`.
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t value, bool& inserted) {
    inserted = false;
    for (std::size_t i = block_home(key, shift_, mask_);; i = (i + 1) & mask_) {
      std::uint32_t& v = slots_[i];
      if (v == kMissing) {
        if (2 * size_ >= slots_.size()) return kMissing;
        v = value;
        ++size_;
        inserted = true;
        return value;
      }
      if (keys_[v] == key) return v;
    }
  }

 private:
  std::vector<std::uint32_t> slots_;
  std::size_t mask_;
  int shift_ = 64;
  const std::uint64_t* keys_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace taskrec::objects

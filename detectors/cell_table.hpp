// The UAVs with a piece in each space-time cell of a near-index
// (detectors/near_index.hpp), for the UAVs a layer of it holds: a placed
// part of 60,000 UAVs has tens of millions of pieces, so an entry is one
// 64-bit word, the cell's key and the UAV packed (pack()), in an
// open-addressing table (linear probing, erased entries marked until the
// next rehash). The table is split in shards by the key's hash, each
// growing on its own, so that growing copies one shard and never holds two
// copies of the whole. A cell's UAVs come in no particular order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace deconflict {

class CellTable {
 public:
  // A key below 2^kKeyBits, a UAV below 2^kUavBits.
  static constexpr int kKeyBits = 36;
  static constexpr int kUavBits = 27;
  static constexpr std::uint64_t pack(std::uint64_t key, int uav) {
    return key << kUavBits | static_cast<std::uint64_t>(uav);
  }
  static constexpr std::uint64_t key_of(std::uint64_t entry) { return entry >> kUavBits; }
  static constexpr int uav_of(std::uint64_t entry) {
    return static_cast<int>(entry & ((std::uint64_t{1} << kUavBits) - 1));
  }

  // UAV `uav` has a piece in cell `key` (once, however often it is said).
  void insert(std::uint64_t key, int uav);
  // It has not (any more).
  void erase(std::uint64_t key, int uav);
  bool empty() const { return live_ == 0; }
  // Entries held.
  std::size_t size() const { return live_; }
  // Appends the UAVs with a piece in cell `key`.
  void append(std::uint64_t key, std::vector<int>& out) const;

 private:
  static constexpr int kShardBits = 6;
  // Never a packed entry: those stay below 2^(kKeyBits + kUavBits).
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint64_t kErased = kEmpty - 1;

  struct Shard {
    std::vector<std::uint64_t> slots;  // 2^bits of them, or none
    int bits = 0;
    std::size_t live = 0;              // entries
    std::size_t used = 0;              // entries and erased marks
  };
  static std::uint64_t hash(std::uint64_t key) { return key * 0x9E3779B97F4A7C15ULL; }
  Shard& shard_of(std::uint64_t h) { return shards_[h >> (64 - kShardBits)]; }
  const Shard& shard_of(std::uint64_t h) const { return shards_[h >> (64 - kShardBits)]; }
  // Where the probe for a key of hash h starts in a shard of 2^bits slots:
  // the hash's high bits after the shard's (a product's low bits mix poorly).
  static std::size_t home(std::uint64_t h, int bits) {
    return static_cast<std::size_t>((h << kShardBits) >> (64 - bits));
  }
  // The shard's live entries in a table of the size they need, without marks.
  static void rehash(Shard& shard);

  std::array<Shard, std::size_t{1} << kShardBits> shards_;
  std::size_t live_ = 0;
};

}  // namespace deconflict

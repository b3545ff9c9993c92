#include "detectors/cell_table.hpp"

namespace deconflict {

void CellTable::rehash(Shard& shard) {
  const std::vector<std::uint64_t> old = std::move(shard.slots);
  int bits = shard.bits > 4 ? shard.bits : 4;
  // At most half full afterwards, so that the next rehash is a quarter of
  // the table's inserts away.
  while ((shard.live + 1) * 2 > std::size_t{1} << bits) ++bits;
  shard.slots.assign(std::size_t{1} << bits, kEmpty);
  shard.bits = bits;
  shard.used = shard.live;
  const std::size_t mask = shard.slots.size() - 1;
  for (const std::uint64_t entry : old) {
    if (entry >= kErased) continue;
    std::size_t i = home(hash(key_of(entry)), bits);
    while (shard.slots[i] != kEmpty) i = (i + 1) & mask;
    shard.slots[i] = entry;
  }
}

void CellTable::insert(std::uint64_t key, int uav) {
  const std::uint64_t entry = pack(key, uav);
  const std::uint64_t h = hash(key);
  Shard& shard = shard_of(h);
  // Linear probing stays short while at most three quarters are taken.
  if ((shard.used + 1) * 4 > shard.slots.size() * 3) rehash(shard);
  const std::size_t mask = shard.slots.size() - 1;
  std::size_t free = shard.slots.size();
  for (std::size_t i = home(h, shard.bits);; i = (i + 1) & mask) {
    const std::uint64_t v = shard.slots[i];
    if (v == entry) return;
    if (v == kErased) {
      if (free == shard.slots.size()) free = i;
    } else if (v == kEmpty) {
      if (free == shard.slots.size()) {
        free = i;
        ++shard.used;
      }
      break;
    }
  }
  shard.slots[free] = entry;
  ++shard.live;
  ++live_;
}

void CellTable::erase(std::uint64_t key, int uav) {
  const std::uint64_t entry = pack(key, uav);
  const std::uint64_t h = hash(key);
  Shard& shard = shard_of(h);
  if (shard.slots.empty()) return;
  const std::size_t mask = shard.slots.size() - 1;
  for (std::size_t i = home(h, shard.bits);; i = (i + 1) & mask) {
    const std::uint64_t v = shard.slots[i];
    if (v == kEmpty) return;
    if (v != entry) continue;
    shard.slots[i] = kErased;
    // No probe goes on past a slot before an empty one: that slot, and the
    // erased marks before it, may be empty too.
    for (std::size_t j = i; shard.slots[j] == kErased && shard.slots[(j + 1) & mask] == kEmpty; j = (j - 1) & mask) {
      shard.slots[j] = kEmpty;
      --shard.used;
    }
    --shard.live;
    --live_;
    return;
  }
}

void CellTable::append(std::uint64_t key, std::vector<int>& out) const {
  const std::uint64_t h = hash(key);
  const Shard& shard = shard_of(h);
  if (shard.live == 0) return;
  const std::size_t mask = shard.slots.size() - 1;
  // An erased mark's key is beyond every key: it never matches.
  for (std::size_t i = home(h, shard.bits); shard.slots[i] != kEmpty; i = (i + 1) & mask)
    if (key_of(shard.slots[i]) == key) out.push_back(uav_of(shard.slots[i]));
}

}  // namespace deconflict

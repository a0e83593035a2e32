// A chunked dataset's B-tree (type 1) and, for the LZ4 filter, every chunk's framing
// and blocks.
#include "run_file_check_detail.hpp"

#include "lz4_block_check.hpp"

#include <algorithm>

namespace wenn::h5::metadata {

u64 checker::chunk_tree(u64 root, const space& s, const std::array<u64, max_rank + 1>& chunk,
                        u64 chunk_bytes, unsigned filters) {
  std::vector<tree_pending> todo{{root, -1}};
  std::set<u64> nodes;
  std::set<std::vector<u64>> chunks;
  const unsigned dims = s.rank + 1;
  const u64 key = 8 + 8 * u64{dims}, keys = 2 * chunk_k_ + 1;
  const u64 node_size = 8 + 2 * O + 2 * chunk_k_ * O + keys * key;
  while (!todo.empty()) {
    const tree_pending n = todo.back();
    todo.pop_back();
    const auto [b, level, used] = tree_node(n, 1, "chunk", node_size, chunk_k_, nodes);
    const std::uint8_t* p = &b[8 + 2 * O];
    for (u64 k = 0; k <= used; ++k, p += key + O) {
      const u64 stored = le(p, 4), mask = le(p + 4, 4);
      for (unsigned d = 0; d < dims; ++d) {
        const u64 off = le(p + 8 + 8 * d, 8);
        // Chunk boundaries; the last key bounds the last chunk, element size included.
        if (off % chunk[d] != 0)
          damaged("chunk B-tree node at " + hex(n.addr) + " has a chunk at offset " +
                  std::to_string(off) + " in dimension " + std::to_string(d) +
                  ", not a chunk boundary");
      }
      if (k == used) break;
      const u64 child = le(p + key, O);
      if (level > 0) {
        todo.push_back({child, level - 1});
        continue;
      }
      std::vector<u64> at(s.rank);
      for (unsigned d = 0; d < s.rank; ++d) {
        at[d] = le(p + 8 + 8 * d, 8);
        if (at[d] >= s.dims[d])
          damaged("chunk B-tree node at " + hex(n.addr) + " has a chunk outside the extent");
      }
      if (!chunks.insert(std::move(at)).second)
        damaged("chunk B-tree node at " + hex(n.addr) + " has a chunk twice");
      if (filters == 0 ? (stored != chunk_bytes || mask != 0)
                       : (stored == 0 || mask >= (u64{1} << filters) ||
                          chunk_bytes / max_expansion > stored))
        damaged("chunk B-tree node at " + hex(n.addr) + " states a chunk of " +
                std::to_string(stored) + " bytes (filter mask " + hex(mask) + "), chunks are " +
                std::to_string(chunk_bytes));
      if (!inside(child, stored))
        damaged("chunk of " + std::to_string(stored) + " bytes at " + hex(child) +
                " lies outside the file");
      if (lz4_last_ && !(mask >> (filters - 1) & 1)) lz4_chunk(child, stored, chunk_bytes);
      count_node();
    }
  }
  return chunks.size();
}

void checker::lz4_chunk(u64 addr, u64 stored, u64 chunk_bytes) {
  if (stored < 12)
    damaged("LZ4 chunk at " + hex(addr) + " of " + std::to_string(stored) + " bytes");
  // At most 4096 blocks, none larger than stored raw: a bound before the read.
  if (stored > 12 + 4 * u64{4096} + chunk_bytes)
    damaged("LZ4 chunk at " + hex(addr) + " of " + std::to_string(stored) +
            " bytes for chunks of " + std::to_string(chunk_bytes));
  read_into(chunk_, addr, stored, "LZ4 chunk");
  const std::uint8_t* c = chunk_.data();
  const u64 size = be(&c[0], 8);
  u64 block = be(&c[8], 4);
  if (size != chunk_bytes || block == 0)
    damaged("LZ4 chunk at " + hex(addr) + " states " + std::to_string(size) +
            " bytes in blocks of " + std::to_string(block) + ", its chunks hold " +
            std::to_string(chunk_bytes));
  if (block > size) block = size;
  u64 at = 12, done = 0;
  for (std::size_t k = 0; done < size; ++k) {
    if (k >= 4096) damaged("LZ4 chunk at " + hex(addr) + " of more than 4096 blocks");
    const u64 want = std::min(block, size - done);
    if (stored - at < 4) damaged("LZ4 chunk at " + hex(addr) + " ends inside a block's size");
    const u64 packed = be(&c[at], 4);
    at += 4;
    if (packed > stored - at || packed > want)
      damaged("LZ4 chunk at " + hex(addr) + " has a block of " + std::to_string(packed) +
              " bytes, " + std::to_string(stored - at) + " left");
    if (packed != want)
      if (const char* why = lz4_block_fault(&c[at], packed, want))
        throw run_file_error(name_ + ": damaged LZ4 data: block " + std::to_string(k) +
                             " of the chunk at " + hex(addr) + " " + why);
    at += packed;
    done += want;
  }
}

} // namespace wenn::h5::metadata

#pragma once
// Private to runfile/src: the walker behind check_run_file (run_file_check.hpp), one
// class whose members are defined by the sections of the HDF5 File Format Specification
// they check (version 0 superblock, version 1 object headers and B-trees):
//   run_file_check.cpp           the file's bytes and the superblock
//   run_file_check_groups.cpp    symbol table entries and nodes, local heaps, B-tree nodes
//   run_file_check_headers.cpp   object headers and what their messages make an object
//   run_file_check_messages.cpp  dataspace, datatype, attribute, fill value, filter
//                                pipeline and layout messages
//   run_file_check_chunks.cpp    chunk B-trees and LZ4 chunks
// Only what wenn's writer produces is accepted.
#include "wenn/runfile/run_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace wenn::h5::metadata {

using u64 = std::uint64_t;
using bytes = std::vector<std::uint8_t>;

constexpr u64 undefined = ~u64{0}; // HDF5's undefined address
constexpr u64 O = 8, L = 8;        // the sizes of offsets and lengths wenn writes

// Caps that bound the walk whatever the file says: a cycle or a huge stated count ends
// in a refusal, not a hang. Far above what any run file holds.
constexpr std::size_t max_objects = 1u << 20;
constexpr std::size_t max_nodes = 1u << 22;
constexpr std::size_t max_chunks_per_header = 4096;
constexpr int max_depth = 64;
constexpr unsigned max_rank = 32;
// wenn's chunks are at most 4 MiB (2^19 log entries of 8 bytes).
constexpr u64 max_chunk_bytes = u64{64} << 20;
// A chunk expands at most this much through deflate (about 1032:1), LZ4 (about 255:1)
// or shuffle (1:1): a stated chunk beyond it is damage, and would have the reader make
// room for far more data than the file can hold.
constexpr u64 max_expansion = 1100;

inline u64 le(const std::uint8_t* p, std::size_t k) {
  u64 v = 0;
  for (std::size_t i = k; i-- > 0;) v = v << 8 | p[i];
  return v;
}

inline std::string hex(u64 v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%llx", static_cast<unsigned long long>(v));
  return b;
}

// a * b, or nullopt past 2^63 (no element count or byte size in a run file is near it).
inline std::optional<u64> times(u64 a, u64 b) {
  if (a != 0 && b > (u64{1} << 63) / a) return std::nullopt;
  return a * b;
}

// What one dataspace, datatype or dataset header says, for the checks across messages.
struct space {
  unsigned rank = 0;
  std::array<u64, max_rank> dims{}, max{};
  u64 elements = 1;
};

struct object {
  u64 addr;
  int depth;
  // From the symbol table entry that led here, when it caches the group's B-tree and
  // heap (libhdf5 may use the cached pair): they must agree with the header's.
  std::optional<std::pair<u64, u64>> cached_stab;
};

class checker {
public:
  checker(const std::filesystem::path& path, std::string name) : name_(std::move(name)) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw run_file_error(name_ + ": no such run file");
    const off_t end = ::lseek(fd_, 0, SEEK_END);
    size_ = end < 0 ? 0 : static_cast<u64>(end);
    eof_ = size_;
  }
  ~checker() { ::close(fd_); }
  checker(const checker&) = delete;
  checker& operator=(const checker&) = delete;

  void run() {
    superblock();
    while (!work_.empty()) {
      const object o = work_.back();
      work_.pop_back();
      header(o);
    }
  }

private:
  [[noreturn]] void damaged(const std::string& what) const {
    throw run_file_error(name_ + ": damaged HDF5 metadata: " + what);
  }
  [[noreturn]] void foreign(const std::string& what) const {
    throw run_file_error(name_ + ": an HDF5 layout wenn does not write (refused): " + what);
  }

  // n bytes at addr, which must lie inside the file as its superblock states it.
  bytes read(u64 addr, u64 n, const char* what) const {
    bytes b;
    read_into(b, addr, n, what);
    return b;
  }
  // n bytes at addr into b, its room reused (one LZ4 chunk after another).
  void read_into(bytes& b, u64 addr, u64 n, const char* what) const;
  bool inside(u64 addr, u64 n) const {
    return addr != undefined && addr <= eof_ && n <= eof_ - addr;
  }
  void count_node() {
    if (++nodes_ > max_nodes) damaged("more than " + std::to_string(max_nodes) + " tree nodes");
  }

  // --- superblock --------------------------------------------------------------------

  void superblock();

  // --- symbol table entries, nodes, heaps --------------------------------------------

  static constexpr u64 entry_size = 2 * O + 24;

  struct local_heap {
    u64 data = 0, size = 0;
    bytes bytes_;
  };

  // One symbol table entry at p (file address at): queue the object it names. heap, if
  // given, holds the names; the root's entry has none.
  void entry(const std::uint8_t* p, u64 at, const local_heap* heap, int depth);

  // The NUL-terminated name at offset off of the heap's data.
  void heap_name(const local_heap& h, u64 off, u64 at, const char* what) const;

  local_heap heap(u64 addr);

  // The group B-tree (type 0) rooted at addr, its names in heap h.
  void group_tree(u64 root, const local_heap& h, int depth);

  // A version-1 B-tree node to visit, and the level its parent gives it (-1 for the
  // root, whose level is what it says).
  struct tree_pending {
    u64 addr;
    int level;
  };
  struct tree_node_read {
    bytes b;
    int level;
    u64 used;
  };

  // The node n of a version-1 B-tree of `type` (0 groups, 1 chunks; `what` names it):
  // reached once, its signature and type, the level its parent expects, at most 2 k
  // entries, its siblings inside the file.
  tree_node_read tree_node(const tree_pending& n, unsigned type, const std::string& what,
                           u64 node_size, u64 k, std::set<u64>& nodes);

  void symbol_node(u64 addr, const local_heap& h, int depth);

  // --- object headers ----------------------------------------------------------------

  struct message {
    unsigned type;
    u64 at;         // file address of its body
    const bytes* b; // the chunk
    u64 off, size;  // its body in the chunk
    const std::uint8_t* data() const { return b->data() + off; }
  };

  void header(const object& o);

  void contents(const object& o, const std::vector<message>& msgs);

  // --- messages ----------------------------------------------------------------------

  space dataspace(const std::uint8_t* p, u64 n, u64 at) const;

  struct type_info {
    u64 size = 0;    // of one element, as stored
    u64 encoded = 0; // bytes of the datatype's own description
  };

  type_info datatype(const std::uint8_t* p, u64 n, u64 at, int nesting) const;

  void attribute(const message& m) const;

  void fill_value(const message& m, u64 esize) const;

  // The filters wenn writes: deflate (1), shuffle (2), LZ4 (32004). Returns their count.
  unsigned filter_pipeline(const message& m, u64 esize);

  void data_layout(const message& m, const space& s, u64 esize, u64 total, unsigned filters);

  // The chunk B-tree (type 1): every node, and every chunk inside the file and inside
  // the extent, none twice. Returns the number of chunks.
  u64 chunk_tree(u64 root, const space& s, const std::array<u64, max_rank + 1>& chunk,
                 u64 chunk_bytes, unsigned filters);

  // An LZ4 chunk (filter 32004, big-endian framing): the original size (8 bytes), the
  // block size (4), then each block's compressed size (4) and bytes, stored raw when
  // that size equals the block's. The plugin trusts all of it: it reads every block's
  // size and bytes without comparing them with the chunk's, and decodes with
  // LZ4_decompress_fast, which trusts the compressed stream. So the framing is checked
  // against the chunk, and every compressed block by lz4_block_fault. One read a chunk.
  void lz4_chunk(u64 addr, u64 stored, u64 chunk_bytes);

  static u64 be(const std::uint8_t* p, std::size_t k) {
    u64 v = 0;
    for (std::size_t i = 0; i < k; ++i) v = v << 8 | p[i];
    return v;
  }

  bytes chunk_;           // the LZ4 chunk being checked, its room kept for the next
  bool lz4_last_ = false; // the dataset being checked ends its pipeline with LZ4
  std::string name_;
  int fd_ = -1;
  u64 size_ = 0, eof_ = 0;
  u64 leaf_k_ = 0, group_k_ = 0, chunk_k_ = 32; // version 0 superblocks imply 32
  std::size_t nodes_ = 0;
  std::set<u64> seen_;
  std::vector<object> work_;
};

} // namespace wenn::h5::metadata

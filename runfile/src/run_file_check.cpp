// The run file's HDF5 metadata checked from its bytes (run_file_check.hpp). The layouts
// are those of the HDF5 File Format Specification (version 0 superblock, version 1
// object headers and B-trees); only what wenn's writer produces is accepted.
#include "run_file_check.hpp"

#include "lz4_block_check.hpp"

#include "wenn/runfile/run_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <optional>
#include <set>
#include <vector>

namespace wenn::h5 {
namespace {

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

u64 le(const std::uint8_t* p, std::size_t k) {
  u64 v = 0;
  for (std::size_t i = k; i-- > 0;) v = v << 8 | p[i];
  return v;
}

std::string hex(u64 v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%llx", static_cast<unsigned long long>(v));
  return b;
}

// a * b, or nullopt past 2^63 (no element count or byte size in a run file is near it).
std::optional<u64> times(u64 a, u64 b) {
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
  void read_into(bytes& b, u64 addr, u64 n, const char* what) const {
    if (addr == undefined || addr > eof_ || n > eof_ - addr)
      damaged(std::string(what) + " at " + hex(addr) + " of " + std::to_string(n) +
              " bytes lies outside the file's " + std::to_string(eof_) + " bytes");
    b.resize(static_cast<std::size_t>(n));
    std::size_t got = 0;
    while (got < b.size()) {
      const ssize_t r =
          ::pread(fd_, b.data() + got, b.size() - got, static_cast<off_t>(addr + got));
      if (r <= 0) damaged(std::string("cannot read ") + what + " at " + hex(addr));
      got += static_cast<std::size_t>(r);
    }
  }
  bool inside(u64 addr, u64 n) const {
    return addr != undefined && addr <= eof_ && n <= eof_ - addr;
  }
  void count_node() {
    if (++nodes_ > max_nodes) damaged("more than " + std::to_string(max_nodes) + " tree nodes");
  }

  // --- superblock --------------------------------------------------------------------

  void superblock() {
    static constexpr std::uint8_t signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    bytes b(std::min<u64>(size_, 8));
    if (size_ >= 8) b = read(0, 8, "signature");
    if (b.size() < 8 || std::memcmp(b.data(), signature, 8) != 0) {
      // libhdf5 also looks after a user block (512, 1024, ... bytes); wenn writes none.
      for (u64 at = 512; at <= size_ - std::min<u64>(size_, 8); at *= 2)
        if (read(at, 8, "signature") == bytes(signature, signature + 8))
          foreign("a user block of " + std::to_string(at) + " bytes before the superblock");
      throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
    }
    if (size_ < 24) throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
    b = read(0, 24, "superblock");
    const unsigned version = b[8];
    if (version > 1)
      foreign("superblock version " + std::to_string(version) + " (wenn writes version 0)");
    if (b[9] != 0 || b[10] != 0 || b[12] != 0)
      foreign("superblock free-space, root entry or shared-message version not 0");
    if (b[13] != O || b[14] != L)
      foreign("offsets of " + std::to_string(b[13]) + " and lengths of " + std::to_string(b[14]) +
              " bytes (wenn writes 8 and 8)");
    leaf_k_ = le(&b[16], 2);
    group_k_ = le(&b[18], 2);
    u64 p = 24;
    if (version == 1) {
      if (size_ < 28) throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
      chunk_k_ = le(read(24, 4, "superblock").data(), 2);
      p = 28;
    }
    // Base address, free space, end of file, driver block; then the root's entry.
    const u64 rest = 4 * O + entry_size;
    if (size_ - std::min(size_, p) < rest)
      throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
    b = read(p, rest, "superblock");
    if (leaf_k_ == 0 || group_k_ == 0 || chunk_k_ == 0 || leaf_k_ > 1024 || group_k_ > 1024 ||
        chunk_k_ > 1024)
      damaged("B-tree K values " + std::to_string(leaf_k_) + ", " + std::to_string(group_k_) +
              ", " + std::to_string(chunk_k_) + " (each 1 to 1024)");
    if (le(&b[0], O) != 0) foreign("a base address of " + hex(le(&b[0], O)));
    if (le(&b[O], O) != undefined) foreign("a free-space block");
    const u64 eof = le(&b[2 * O], O);
    if (le(&b[3 * O], O) != undefined) foreign("a file driver information block");
    if (eof > size_)
      throw run_file_error(name_ + ": truncated: its superblock says " + std::to_string(eof) +
                           " bytes, the file has " + std::to_string(size_) +
                           " (cannot open as HDF5)");
    eof_ = eof;
    entry(&b[4 * O], p + 4 * O, nullptr, 0);
  }

  // --- symbol table entries, nodes, heaps --------------------------------------------

  static constexpr u64 entry_size = 2 * O + 24;

  struct local_heap {
    u64 data = 0, size = 0;
    bytes bytes_;
  };

  // One symbol table entry at p (file address at): queue the object it names. heap, if
  // given, holds the names; the root's entry has none.
  void entry(const std::uint8_t* p, u64 at, const local_heap* heap, int depth) {
    const u64 name = le(p, O), addr = le(p + O, O), cache = le(p + 2 * O, 4);
    if (heap) heap_name(*heap, name, at, "symbol table entry");
    if (cache > 1)
      foreign("symbol table entry at " + hex(at) + " of cache type " + std::to_string(cache) +
              " (a soft link?)");
    if (!inside(addr, 16))
      damaged("symbol table entry at " + hex(at) + " points at " + hex(addr) +
              ", outside the file");
    if (!seen_.insert(addr).second)
      damaged("object header at " + hex(addr) + " is reached twice (a cycle?)");
    if (seen_.size() > max_objects)
      damaged("more than " + std::to_string(max_objects) + " objects");
    object o{addr, depth, std::nullopt};
    if (cache == 1) o.cached_stab = {{le(p + 2 * O + 8, O), le(p + 2 * O + 8 + O, O)}};
    work_.push_back(o);
  }

  // The NUL-terminated name at offset off of the heap's data.
  void heap_name(const local_heap& h, u64 off, u64 at, const char* what) const {
    if (off >= h.size || std::memchr(&h.bytes_[off], 0, h.size - off) == nullptr)
      damaged(std::string(what) + " at " + hex(at) + " names heap offset " + std::to_string(off) +
              ", outside the " + std::to_string(h.size) + "-byte local heap");
  }

  local_heap heap(u64 addr) {
    count_node();
    const bytes b = read(addr, 8 + 2 * L + O, "local heap");
    if (std::memcmp(b.data(), "HEAP", 4) != 0 || b[4] != 0)
      damaged("no local heap (version 0) at " + hex(addr));
    local_heap h;
    h.size = le(&b[8], L);
    const u64 free = le(&b[8 + L], L);
    h.data = le(&b[8 + 2 * L], O);
    if (h.size == 0 || h.size > (u64{1} << 30) || !inside(h.data, h.size))
      damaged("local heap at " + hex(addr) + " states " + std::to_string(h.size) +
              " bytes of data at " + hex(h.data) + ", outside the file");
    h.bytes_ = read(h.data, h.size, "local heap data");
    // The free list: blocks (next offset, size) inside the data, each after the last.
    u64 at = free, last = 0;
    for (std::size_t k = 0; at != 1 && at != undefined; ++k) {
      if (at % 8 != 0 || at < last || at > h.size || 2 * L > h.size - at || k > h.size / 16)
        damaged("local heap at " + hex(addr) + " has a free block at offset " + std::to_string(at) +
                " outside its data");
      const u64 next = le(&h.bytes_[at], L), size = le(&h.bytes_[at + L], L);
      if (size < 2 * L || size > h.size - at)
        damaged("local heap at " + hex(addr) + " has a free block of " + std::to_string(size) +
                " bytes at offset " + std::to_string(at));
      last = at + size;
      at = next;
    }
    return h;
  }

  // The group B-tree (type 0) rooted at addr, its names in heap h.
  void group_tree(u64 root, const local_heap& h, int depth) {
    std::vector<tree_pending> todo{{root, -1}};
    std::set<u64> nodes;
    const u64 keys = 2 * group_k_ + 1, node_size = 8 + 2 * O + 2 * group_k_ * O + keys * L;
    while (!todo.empty()) {
      const tree_pending n = todo.back();
      todo.pop_back();
      const auto [b, level, used] = tree_node(n, 0, "group", node_size, group_k_, nodes);
      const std::uint8_t* p = &b[8 + 2 * O];
      for (u64 k = 0; k <= used; ++k, p += L + O) {
        heap_name(h, le(p, L), n.addr, "group B-tree key");
        if (k == used) break;
        const u64 child = le(p + L, O);
        if (level > 0)
          todo.push_back({child, level - 1});
        else
          symbol_node(child, h, depth);
      }
    }
  }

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
                           u64 node_size, u64 k, std::set<u64>& nodes) {
    count_node();
    if (!nodes.insert(n.addr).second) damaged("B-tree node at " + hex(n.addr) + " reached twice");
    tree_node_read t{read(n.addr, node_size, (what + " B-tree node").c_str()), 0, 0};
    const bytes& b = t.b;
    if (std::memcmp(b.data(), "TREE", 4) != 0 || b[4] != type)
      damaged("no " + what + " B-tree node at " + hex(n.addr));
    t.level = b[5];
    t.used = le(&b[6], 2);
    if ((n.level >= 0 && t.level != n.level) || t.level > max_depth || t.used > 2 * k)
      damaged(what + " B-tree node at " + hex(n.addr) + " of level " + std::to_string(t.level) +
              " with " + std::to_string(t.used) + " entries");
    for (u64 s : {le(&b[8], O), le(&b[8 + O], O)})
      if (s != undefined && !inside(s, 8))
        damaged("B-tree node at " + hex(n.addr) + " has a sibling at " + hex(s) +
                ", outside the file");
    return t;
  }

  void symbol_node(u64 addr, const local_heap& h, int depth) {
    count_node();
    const bytes b = read(addr, 8 + 2 * leaf_k_ * entry_size, "symbol table node");
    if (std::memcmp(b.data(), "SNOD", 4) != 0 || b[4] != 1)
      damaged("no symbol table node (version 1) at " + hex(addr));
    const u64 n = le(&b[6], 2);
    if (n > 2 * leaf_k_)
      damaged("symbol table node at " + hex(addr) + " states " + std::to_string(n) +
              " entries, it holds at most " + std::to_string(2 * leaf_k_));
    for (u64 k = 0; k < n; ++k)
      entry(&b[8 + k * entry_size], addr + 8 + k * entry_size, &h, depth + 1);
  }

  // --- object headers ----------------------------------------------------------------

  struct message {
    unsigned type;
    u64 at;         // file address of its body
    const bytes* b; // the chunk
    u64 off, size;  // its body in the chunk
    const std::uint8_t* data() const { return b->data() + off; }
  };

  void header(const object& o) {
    if (o.depth > max_depth) damaged("groups nested deeper than " + std::to_string(max_depth));
    const bytes pre = read(o.addr, 16, "object header");
    if (pre[0] != 1)
      foreign("object header at " + hex(o.addr) + " of version " + std::to_string(pre[0]) +
              " (wenn writes version 1)");
    const u64 stated = le(&pre[2], 2);
    std::vector<std::pair<u64, u64>> blocks{{o.addr + 16, le(&pre[8], 4)}};
    std::deque<bytes> chunks; // the messages point into them
    std::vector<message> msgs;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      if (k >= max_chunks_per_header)
        damaged("object header at " + hex(o.addr) + " has more than " +
                std::to_string(max_chunks_per_header) + " continuation blocks");
      const auto [addr, size] = blocks[k];
      if (size % 8 != 0 || size < 8)
        damaged("object header chunk at " + hex(addr) + " of " + std::to_string(size) + " bytes");
      chunks.push_back(read(addr, size, "object header chunk"));
      const bytes& b = chunks.back();
      for (u64 p = 0; p < size;) {
        if (size - p < 8)
          damaged("object header chunk at " + hex(addr) + " ends inside a message's header");
        const unsigned type = static_cast<unsigned>(le(&b[p], 2));
        const u64 msize = le(&b[p + 2], 2), flags = b[p + 4], body = p + 8;
        if (msize > size - body || msize % 8 != 0)
          damaged("message at " + hex(addr + p) + " states " + std::to_string(msize) +
                  " bytes, its chunk has " + std::to_string(size - body) + " left");
        if (flags & 0x02) foreign("a shared message at " + hex(addr + p));
        if (msgs.size() >= stated)
          damaged("object header at " + hex(o.addr) + " holds more than the " +
                  std::to_string(stated) + " messages it states");
        msgs.push_back({type, addr + body, &b, body, msize});
        if (type == 0x10) {
          if (msize < O + L) damaged("continuation message at " + hex(addr + body) + " too short");
          const u64 ca = le(&b[body], O), cs = le(&b[body + O], L);
          for (const auto& bl : blocks)
            if (bl.first == ca) damaged("continuation block at " + hex(ca) + " reached twice");
          if (!inside(ca, cs))
            damaged("continuation message at " + hex(addr + body) + " points at " +
                    std::to_string(cs) + " bytes at " + hex(ca) + ", outside the file");
          blocks.emplace_back(ca, cs);
        }
        p = body + msize;
      }
    }
    if (msgs.size() != stated)
      damaged("object header at " + hex(o.addr) + " states " + std::to_string(stated) +
              " messages and holds " + std::to_string(msgs.size()));
    contents(o, msgs);
  }

  void contents(const object& o, const std::vector<message>& msgs) {
    const message *stab = nullptr, *sp = nullptr, *dt = nullptr, *layout = nullptr,
                  *pline = nullptr, *fill = nullptr, *old_fill = nullptr;
    auto once = [&](const message*& slot, const message& m, const char* what) {
      if (slot) damaged("object header at " + hex(o.addr) + " has two " + what + " messages");
      slot = &m;
    };
    std::vector<const message*> attributes;
    for (const auto& m : msgs) {
      switch (m.type) {
      case 0x00:
        break; // free space
      case 0x10:
        break; // continuation, followed above
      case 0x01:
        once(sp, m, "dataspace");
        break;
      case 0x03:
        once(dt, m, "datatype");
        break;
      case 0x04:
        once(old_fill, m, "old fill value");
        break;
      case 0x05:
        once(fill, m, "fill value");
        break;
      case 0x08:
        once(layout, m, "layout");
        break;
      case 0x0b:
        once(pline, m, "filter pipeline");
        break;
      case 0x0c:
        attributes.push_back(&m);
        break;
      case 0x0e:
        if (m.size < 16) damaged("modification time message at " + hex(m.at) + " too short");
        break;
      case 0x11:
        once(stab, m, "symbol table");
        break;
      case 0x12:
        if (m.size < 8 || m.data()[0] != 1)
          damaged("modification time message at " + hex(m.at) + " of version " +
                  std::to_string(m.size ? m.data()[0] : 0) + " or too short");
        break;
      default:
        foreign("a message of type " + hex(m.type) + " at " + hex(m.at) +
                " in the object header at " + hex(o.addr));
      }
    }
    for (const message* a : attributes) attribute(*a);
    if (stab) {
      if (sp || dt || layout || pline || fill || old_fill)
        damaged("object header at " + hex(o.addr) + " is both a group and a dataset");
      if (stab->size < 2 * O) damaged("symbol table message at " + hex(stab->at) + " too short");
      const u64 tree = le(stab->data(), O), heap_addr = le(stab->data() + O, O);
      if (o.cached_stab && *o.cached_stab != std::pair<u64, u64>{tree, heap_addr})
        damaged("group at " + hex(o.addr) +
                " has a B-tree and heap other than its symbol table entry says");
      const local_heap h = heap(heap_addr);
      group_tree(tree, h, o.depth);
      return;
    }
    if (o.cached_stab) damaged("symbol table entry caches a group, " + hex(o.addr) + " is none");
    if (!sp || !dt || !layout)
      foreign("object header at " + hex(o.addr) + " is neither a group nor a dataset");
    const space s = dataspace(sp->data(), sp->size, sp->at);
    const u64 esize = datatype(dt->data(), dt->size, dt->at, 0).size;
    const auto bytes_total = times(s.elements, esize);
    if (!bytes_total) damaged("dataset at " + hex(o.addr) + " is too large");
    if (fill) fill_value(*fill, esize);
    if (old_fill && (old_fill->size < 4 || le(old_fill->data(), 4) > old_fill->size - 4))
      damaged("old fill value message at " + hex(old_fill->at) + " overruns its message");
    lz4_last_ = false;
    const unsigned filters = pline ? filter_pipeline(*pline, esize) : 0;
    data_layout(*layout, s, esize, *bytes_total, filters);
  }

  // --- messages ----------------------------------------------------------------------

  space dataspace(const std::uint8_t* p, u64 n, u64 at) const {
    if (n < 8) damaged("dataspace at " + hex(at) + " of " + std::to_string(n) + " bytes");
    const unsigned version = p[0], rank = p[1], flags = p[2];
    if (version != 1 && version != 2)
      foreign("dataspace at " + hex(at) + " of version " + std::to_string(version));
    if (rank > max_rank)
      damaged("dataspace at " + hex(at) + " of rank " + std::to_string(rank) + " (at most 32)");
    if (flags & ~1u) foreign("dataspace at " + hex(at) + " with flags " + hex(flags));
    if (version == 2 && (p[3] > 1 || (p[3] == 0) != (rank == 0)))
      foreign("dataspace at " + hex(at) + " of type " + std::to_string(p[3]) + " (a null one?)");
    const u64 head = version == 1 ? 8 : 4;
    const u64 need = head + u64{rank} * L * ((flags & 1) ? 2 : 1);
    if (need > n)
      damaged("dataspace at " + hex(at) + " of rank " + std::to_string(rank) + " needs " +
              std::to_string(need) + " bytes, it has " + std::to_string(n));
    space s;
    s.rank = rank;
    for (unsigned k = 0; k < rank; ++k) {
      s.dims[k] = le(p + head + k * L, L);
      s.max[k] = (flags & 1) ? le(p + head + (rank + k) * L, L) : s.dims[k];
      if (s.max[k] != undefined && s.dims[k] > s.max[k])
        damaged("dataspace at " + hex(at) + " is larger than its maximum");
      const auto e = times(s.elements, s.dims[k]);
      if (!e) damaged("dataspace at " + hex(at) + " of too many elements");
      s.elements = *e;
    }
    return s;
  }

  struct type_info {
    u64 size = 0;    // of one element, as stored
    u64 encoded = 0; // bytes of the datatype's own description
  };

  type_info datatype(const std::uint8_t* p, u64 n, u64 at, int nesting) const {
    if (n < 8) damaged("datatype at " + hex(at) + " of " + std::to_string(n) + " bytes");
    const unsigned cls = p[0] & 0x0f, version = p[0] >> 4;
    const unsigned bits = static_cast<unsigned>(le(p + 1, 3));
    const u64 size = le(p + 4, 4);
    if (version < 1 || version > 3)
      foreign("datatype at " + hex(at) + " of version " + std::to_string(version));
    auto need = [&](u64 k) {
      if (n < k)
        damaged("datatype at " + hex(at) + " of class " + std::to_string(cls) + " needs " +
                std::to_string(k) + " bytes, it has " + std::to_string(n));
    };
    switch (cls) {
    case 0: { // fixed point: little-endian, zero padding, all bits used
      need(12);
      const u64 offset = le(p + 8, 2), precision = le(p + 10, 2);
      if ((bits & ~0x08u) != 0 || (size != 1 && size != 2 && size != 4 && size != 8) ||
          offset != 0 || precision != 8 * size)
        foreign("integer datatype at " + hex(at) + " of " + std::to_string(size) + " bytes, bits " +
                hex(bits) + ", precision " + std::to_string(precision));
      return {size, 12};
    }
    case 1: { // IEEE little-endian binary32 or binary64, as written by HDF5
      need(20);
      // Bit fields (3), size (4), offset, precision, exponent and mantissa places, bias.
      static constexpr std::uint8_t f32[19] = {0x20, 31, 0, 4, 0,  0,   0, 0, 0, 32,
                                               0,    23, 8, 0, 23, 127, 0, 0, 0};
      static constexpr std::uint8_t f64[19] = {0x20, 63, 0,  8, 0,  0,    0, 0, 0, 64,
                                               0,    52, 11, 0, 52, 0xff, 3, 0, 0};
      if (std::memcmp(p + 1, f32, 19) != 0 && std::memcmp(p + 1, f64, 19) != 0)
        foreign("floating-point datatype at " + hex(at) + " other than IEEE little-endian");
      return {size, 20};
    }
    case 3: // fixed-length string
      if (size == 0 || (bits & 0x0f) > 2 || ((bits >> 4) & 0x0f) > 1 || (bits >> 8) != 0)
        foreign("string datatype at " + hex(at) + " of " + std::to_string(size) + " bytes, bits " +
                hex(bits));
      return {size, 8};
    case 9: { // variable-length string of 1-byte characters, as wenn wrote text before
      if (nesting > 0 || (bits & 0x0f) != 1 || ((bits >> 4) & 0x0f) > 2 ||
          ((bits >> 8) & 0x0f) > 1 || (bits >> 12) != 0 || size != 4 + O + 4)
        foreign("variable-length datatype at " + hex(at) + " other than a string");
      const type_info base = datatype(p + 8, n - 8, at + 8, nesting + 1);
      if (base.size != 1)
        foreign("variable-length string at " + hex(at) + " of " + std::to_string(base.size) +
                "-byte characters");
      return {size, 8 + base.encoded};
    }
    default:
      foreign("datatype at " + hex(at) + " of class " + std::to_string(cls));
    }
  }

  void attribute(const message& m) const {
    const std::uint8_t* p = m.data();
    const u64 n = m.size;
    if (n < 8) damaged("attribute message at " + hex(m.at) + " of " + std::to_string(n) + " bytes");
    const unsigned version = p[0];
    if (version < 1 || version > 3)
      foreign("attribute message at " + hex(m.at) + " of version " + std::to_string(version));
    if (version > 1 && p[1] != 0)
      foreign("attribute message at " + hex(m.at) + " with a shared datatype or dataspace");
    const u64 name = le(p + 2, 2), type = le(p + 4, 2), sp = le(p + 6, 2);
    auto span = [&](u64 k) { return version == 1 ? (k + 7) / 8 * 8 : k; };
    u64 q = version == 3 ? 9 : 8;
    auto part = [&](u64 k, const char* what) {
      if (q > n || span(k) > n - q)
        damaged("attribute message at " + hex(m.at) + " states a " + what + " of " +
                std::to_string(k) + " bytes in a " + std::to_string(n) + "-byte message");
      const u64 at = q;
      q += span(k);
      return at;
    };
    const u64 name_at = part(name, "name");
    // The name and its NUL, nothing after: libhdf5 copies it as a C string.
    if (name == 0 || std::memchr(p + name_at, 0, name) != p + name_at + name - 1)
      damaged("attribute message at " + hex(m.at) + " has a name not ending in its " +
              std::to_string(name) + " bytes");
    const u64 type_at = part(type, "datatype");
    const type_info t = datatype(p + type_at, type, m.at + type_at, 0);
    const u64 space_at = part(sp, "dataspace");
    const space s = dataspace(p + space_at, sp, m.at + space_at);
    const auto data = times(s.elements, t.size);
    if (!data || q > n || *data > n - q)
      damaged("attribute message at " + hex(m.at) + " holds " + std::to_string(s.elements) +
              " elements of " + std::to_string(t.size) + " bytes in " +
              std::to_string(q > n ? 0 : n - q) + " bytes");
  }

  void fill_value(const message& m, u64 esize) const {
    const std::uint8_t* p = m.data();
    const u64 n = m.size;
    if (n < 4) damaged("fill value message at " + hex(m.at) + " too short");
    const unsigned version = p[0];
    u64 q = 0;
    bool has_value = false;
    if (version == 1 || version == 2) {
      if (p[1] < 1 || p[1] > 3 || p[2] > 2 || p[3] > 1)
        damaged("fill value message at " + hex(m.at) + " of unknown times");
      has_value = version == 1 || p[3] == 1;
      q = 4;
    } else if (version == 3) {
      if ((p[1] & 3) == 0 || ((p[1] >> 2) & 3) > 2 || (p[1] & 0xc0) != 0 ||
          ((p[1] & 0x10) && (p[1] & 0x20)))
        damaged("fill value message at " + hex(m.at) + " with flags " + hex(p[1]));
      has_value = (p[1] & 0x20) != 0;
      q = 2;
    } else {
      foreign("fill value message at " + hex(m.at) + " of version " + std::to_string(version));
    }
    if (!has_value) return;
    if (n - q < 4) damaged("fill value message at " + hex(m.at) + " too short");
    const u64 size = le(p + q, 4);
    if (size > n - q - 4 || (size != 0 && size != esize))
      damaged("fill value message at " + hex(m.at) + " states a value of " + std::to_string(size) +
              " bytes (elements of " + std::to_string(esize) + ", " + std::to_string(n - q - 4) +
              " bytes left)");
  }

  // The filters wenn writes: deflate (1), shuffle (2), LZ4 (32004). Returns their count.
  unsigned filter_pipeline(const message& m, u64 esize) {
    const std::uint8_t* p = m.data();
    const u64 n = m.size;
    if (n < 2) damaged("filter pipeline at " + hex(m.at) + " too short");
    const unsigned version = p[0], count = p[1];
    if (version != 1 && version != 2)
      foreign("filter pipeline at " + hex(m.at) + " of version " + std::to_string(version));
    if (count == 0 || count > 32)
      damaged("filter pipeline at " + hex(m.at) + " of " + std::to_string(count) + " filters");
    u64 q = version == 1 ? 8 : 2;
    for (unsigned k = 0; k < count; ++k) {
      auto need = [&](u64 len) {
        if (q > n || len > n - q)
          damaged("filter " + std::to_string(k + 1) + " of the pipeline at " + hex(m.at) +
                  " overruns its " + std::to_string(n) + "-byte message");
      };
      need(2);
      const u64 id = le(p + q, 2);
      const bool named = version == 1 || id >= 256;
      need(named ? 8 : 6);
      const u64 name_len = named ? le(p + q + 2, 2) : 0;
      q += named ? 4 : 2;
      const u64 flags = le(p + q, 2), values = le(p + q + 2, 2);
      q += 4;
      if (id != 1 && id != 2 && id != 32004)
        foreign("filter " + std::to_string(id) + " in the pipeline at " + hex(m.at));
      if (id == 32004 && k + 1 != count)
        foreign("LZ4 before another filter in the pipeline at " + hex(m.at));
      lz4_last_ = id == 32004;
      if (flags & ~1u) damaged("filter " + std::to_string(id) + " with flags " + hex(flags));
      const u64 name_span = version == 1 ? (name_len + 7) / 8 * 8 : name_len;
      need(name_span);
      if (name_len > 0 && std::memchr(p + q, 0, name_len) == nullptr)
        damaged("filter " + std::to_string(id) + " at " + hex(m.at) + " has an unended name");
      q += name_span;
      if (values > 8)
        damaged("filter " + std::to_string(id) + " at " + hex(m.at) + " with " +
                std::to_string(values) + " parameters");
      need(4 * values);
      if (id == 2 && (values != 1 || le(p + q, 4) != esize))
        damaged("shuffle filter at " + hex(m.at) + " for elements other than the dataset's");
      if (id == 1 && (values != 1 || le(p + q, 4) > 9))
        damaged("deflate filter at " + hex(m.at) + " of an unknown level");
      q += 4 * values;
      if (version == 1 && values % 2 == 1) {
        need(4);
        q += 4;
      }
    }
    return count;
  }

  void data_layout(const message& m, const space& s, u64 esize, u64 total, unsigned filters) {
    const std::uint8_t* p = m.data();
    const u64 n = m.size;
    if (n < 2) damaged("layout message at " + hex(m.at) + " too short");
    if (p[0] != 3)
      foreign("layout message at " + hex(m.at) + " of version " + std::to_string(p[0]) +
              " (wenn writes version 3)");
    const unsigned cls = p[1];
    if (cls != 2 && filters > 0)
      damaged("filters on a dataset that is not chunked (layout at " + hex(m.at) + ")");
    if (cls == 0) { // compact
      if (n < 4 || le(p + 2, 2) != total || total > n - 4)
        damaged("compact layout at " + hex(m.at) + " states " + std::to_string(le(p + 2, 2)) +
                " bytes for " + std::to_string(total));
    } else if (cls == 1) { // contiguous
      if (n < 2 + O + L) damaged("contiguous layout at " + hex(m.at) + " too short");
      const u64 addr = le(p + 2, O), size = le(p + 2 + O, L);
      if (size != total)
        damaged("contiguous layout at " + hex(m.at) + " states " + std::to_string(size) +
                " bytes for a dataset of " + std::to_string(total));
      // Unallocated only when empty: else the reader would make room for data the file
      // does not hold.
      if (addr == undefined ? size != 0 : !inside(addr, size))
        damaged("contiguous layout at " + hex(m.at) + " puts " + std::to_string(size) +
                " bytes at " + hex(addr) + ", outside the file");
    } else if (cls == 2) { // chunked, indexed by a version 1 B-tree
      if (n < 3 + O) damaged("chunked layout at " + hex(m.at) + " too short");
      const unsigned dims = p[2];
      if (dims != s.rank + 1 || s.rank == 0 || n < 3 + O + 4 * u64{dims})
        damaged("chunked layout at " + hex(m.at) + " of " + std::to_string(dims) +
                " dimensions for a dataset of rank " + std::to_string(s.rank));
      const u64 tree = le(p + 3, O);
      std::array<u64, max_rank + 1> chunk{};
      u64 chunk_bytes = 1;
      for (unsigned k = 0; k < dims; ++k) {
        chunk[k] = le(p + 3 + O + 4 * k, 4);
        const auto b = times(chunk_bytes, chunk[k]);
        if (chunk[k] == 0 || !b || *b > max_chunk_bytes)
          damaged("chunked layout at " + hex(m.at) + " of chunks of " + std::to_string(chunk[k]) +
                  " elements in dimension " + std::to_string(k) + " (or over 64 MiB)");
        chunk_bytes = *b;
      }
      if (chunk[s.rank] != esize)
        damaged("chunked layout at " + hex(m.at) + " of " + std::to_string(chunk[s.rank]) +
                "-byte elements, its datatype's are " + std::to_string(esize));
      // Every chunk of the extent present, as wenn writes them: the extent (and so what
      // the reader allocates) is then bounded by the file, not by what it states.
      u64 expected = 1;
      for (unsigned k = 0; k < s.rank; ++k) {
        const auto e = times(expected, s.dims[k] / chunk[k] + (s.dims[k] % chunk[k] != 0));
        if (!e || *e > max_nodes)
          damaged("chunked dataset at " + hex(m.at) + " of too many chunks");
        expected = *e;
      }
      const u64 found = tree == undefined ? 0 : chunk_tree(tree, s, chunk, chunk_bytes, filters);
      if (found != expected)
        damaged("chunked dataset (layout at " + hex(m.at) + ") has " + std::to_string(found) +
                " of its " + std::to_string(expected) + " chunks");
    } else {
      foreign("layout message at " + hex(m.at) + " of class " + std::to_string(cls));
    }
  }

  // The chunk B-tree (type 1): every node, and every chunk inside the file and inside
  // the extent, none twice. Returns the number of chunks.
  u64 chunk_tree(u64 root, const space& s, const std::array<u64, max_rank + 1>& chunk,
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

  // An LZ4 chunk (filter 32004, big-endian framing): the original size (8 bytes), the
  // block size (4), then each block's compressed size (4) and bytes, stored raw when
  // that size equals the block's. The plugin trusts all of it: it reads every block's
  // size and bytes without comparing them with the chunk's, and decodes with
  // LZ4_decompress_fast, which trusts the compressed stream. So the framing is checked
  // against the chunk, and every compressed block by lz4_block_fault. One read a chunk.
  void lz4_chunk(u64 addr, u64 stored, u64 chunk_bytes) {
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

} // namespace

void check_run_file(const std::filesystem::path& path, const std::string& name) {
  checker c(path, name);
  c.run();
}

} // namespace wenn::h5

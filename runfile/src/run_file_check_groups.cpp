// Groups as wenn writes them: symbol table entries and nodes, local heaps, and the nodes
// of version 1 B-trees (groups' and chunks').
#include "run_file_check_detail.hpp"

#include <cstring>

namespace wenn::h5::metadata {

void checker::entry(const std::uint8_t* p, u64 at, const local_heap* heap, int depth) {
  const u64 name = le(p, O), addr = le(p + O, O), cache = le(p + 2 * O, 4);
  if (heap) heap_name(*heap, name, at, "symbol table entry");
  if (cache > 1)
    foreign("symbol table entry at " + hex(at) + " of cache type " + std::to_string(cache) +
            " (a soft link?)");
  if (!inside(addr, 16))
    damaged("symbol table entry at " + hex(at) + " points at " + hex(addr) + ", outside the file");
  if (!seen_.insert(addr).second)
    damaged("object header at " + hex(addr) + " is reached twice (a cycle?)");
  if (seen_.size() > max_objects) damaged("more than " + std::to_string(max_objects) + " objects");
  object o{addr, depth, std::nullopt};
  if (cache == 1) o.cached_stab = {{le(p + 2 * O + 8, O), le(p + 2 * O + 8 + O, O)}};
  work_.push_back(o);
}

void checker::heap_name(const local_heap& h, u64 off, u64 at, const char* what) const {
  if (off >= h.size || std::memchr(&h.bytes_[off], 0, h.size - off) == nullptr)
    damaged(std::string(what) + " at " + hex(at) + " names heap offset " + std::to_string(off) +
            ", outside the " + std::to_string(h.size) + "-byte local heap");
}

checker::local_heap checker::heap(u64 addr) {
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

void checker::group_tree(u64 root, const local_heap& h, int depth) {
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

checker::tree_node_read checker::tree_node(const tree_pending& n, unsigned type,
                                           const std::string& what, u64 node_size, u64 k,
                                           std::set<u64>& nodes) {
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

void checker::symbol_node(u64 addr, const local_heap& h, int depth) {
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

} // namespace wenn::h5::metadata

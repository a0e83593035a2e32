// Object headers (version 1, with continuation blocks), and what their messages make
// an object: a group or a dataset.
#include "run_file_check_detail.hpp"

#include <cstring>
#include <deque>

namespace wenn::h5::metadata {

void checker::header(const object& o) {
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

void checker::contents(const object& o, const std::vector<message>& msgs) {
  const message *stab = nullptr, *sp = nullptr, *dt = nullptr, *layout = nullptr, *pline = nullptr,
                *fill = nullptr, *old_fill = nullptr;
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

} // namespace wenn::h5::metadata

// The messages of an object header libhdf5 will decode: dataspace, datatype, attribute,
// fill value, filter pipeline and layout.
#include "run_file_check_detail.hpp"

#include <cstring>

namespace wenn::h5::metadata {

space checker::dataspace(const std::uint8_t* p, u64 n, u64 at) const {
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

checker::type_info checker::datatype(const std::uint8_t* p, u64 n, u64 at, int nesting) const {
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
    if ((bits & ~0x08u) != 0 || (size != 1 && size != 2 && size != 4 && size != 8) || offset != 0 ||
        precision != 8 * size)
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
    if (nesting > 0 || (bits & 0x0f) != 1 || ((bits >> 4) & 0x0f) > 2 || ((bits >> 8) & 0x0f) > 1 ||
        (bits >> 12) != 0 || size != 4 + O + 4)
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

void checker::attribute(const message& m) const {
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

void checker::fill_value(const message& m, u64 esize) const {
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

unsigned checker::filter_pipeline(const message& m, u64 esize) {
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

void checker::data_layout(const message& m, const space& s, u64 esize, u64 total,
                          unsigned filters) {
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
      damaged("contiguous layout at " + hex(m.at) + " puts " + std::to_string(size) + " bytes at " +
              hex(addr) + ", outside the file");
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
      if (!e || *e > max_nodes) damaged("chunked dataset at " + hex(m.at) + " of too many chunks");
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

} // namespace wenn::h5::metadata

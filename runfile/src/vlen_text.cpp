#include "vlen_text.hpp"

#include "hdf5_detail.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <utility>
#include <vector>

namespace wenn::h5 {
namespace {

using bytes = std::vector<std::uint8_t>;

// A little-endian unsigned number of k <= 8 bytes.
std::uint64_t le(const std::uint8_t* p, std::size_t k) {
  std::uint64_t v = 0;
  for (std::size_t i = k; i-- > 0;) v = v << 8 | p[i];
  return v;
}

std::uint64_t round8(std::uint64_t n) {
  return (n + 7) / 8 * 8;
}

// The bytes of the file obj is in, each range checked against the file's size.
class file_bytes {
public:
  explicit file_bytes(hid_t obj) {
    handle f(H5Iget_file_id(obj), H5Fclose);
    if (!f) return;
    const ssize_t n = H5Fget_name(f.get(), nullptr, 0);
    if (n <= 0) return;
    std::string name(static_cast<std::size_t>(n), '\0');
    if (H5Fget_name(f.get(), name.data(), name.size() + 1) != n) return;
    handle fcpl(H5Fget_create_plist(f.get()), H5Pclose);
    hsize_t userblock = 0;
    if (!fcpl || H5Pget_sizes(fcpl.get(), &offset_size, &length_size) < 0 ||
        H5Pget_userblock(fcpl.get(), &userblock) < 0)
      return;
    if (offset_size < 2 || offset_size > 8 || length_size < 2 || length_size > 8) return;
    in_.open(name, std::ios::binary | std::ios::ate);
    if (!in_) return;
    size_ = static_cast<std::uint64_t>(in_.tellg());
    base_ = userblock; // addresses count from the superblock, after the user block
    ok_ = base_ <= size_;
  }
  bool ok() const { return ok_; }

  // Bytes [addr, addr + n) of the file's address space into out; false past its end.
  bool read(std::uint64_t addr, std::uint64_t n, bytes& out) {
    const std::uint64_t room = size_ - base_;
    if (!ok_ || addr > room || n > room - addr) return false;
    out.resize(static_cast<std::size_t>(n));
    in_.seekg(static_cast<std::streamoff>(base_ + addr));
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
    return static_cast<bool>(in_);
  }

  std::size_t offset_size = 0, length_size = 0;

private:
  std::ifstream in_;
  std::uint64_t size_ = 0, base_ = 0;
  bool ok_ = false;
};

// Where a variable-length string's characters are: its length, then the global heap
// collection's address and the object's index in it.
struct vlen_ref {
  std::uint64_t length = 0, collection = 0, index = 0;
};

bool decode_ref(file_bytes& f, const std::uint8_t* p, std::uint64_t size, vlen_ref& r) {
  if (size < 8 + f.offset_size) return false;
  r.length = le(p, 4);
  r.collection = le(p + 4, f.offset_size);
  r.index = le(p + 4 + f.offset_size, 4);
  return true;
}

// The string r points at: object r.index of a version 1 global heap collection, which
// must lie wholly inside the collection and be exactly r.length bytes long.
std::optional<std::string> heap_string(file_bytes& f, const vlen_ref& r) {
  if (r.length == 0) return std::string(); // an empty string has no heap object
  const std::uint64_t head = 8 + f.length_size, object_head = 8 + f.length_size;
  bytes b;
  if (!f.read(r.collection, head, b) || std::memcmp(b.data(), "GCOL", 4) != 0 || b[4] != 1)
    return std::nullopt;
  const std::uint64_t size = le(&b[8], f.length_size);
  if (size < head || !f.read(r.collection, size, b)) return std::nullopt;
  for (std::uint64_t p = head; object_head <= size - p;) {
    const std::uint64_t index = le(&b[p], 2), length = le(&b[p + 8], f.length_size);
    const std::uint64_t data = p + object_head;
    if (index == 0) break; // the free space, which ends the objects
    if (length > size - data) return std::nullopt;
    if (index == r.index) {
      if (length != r.length) return std::nullopt;
      return std::string(reinterpret_cast<const char*>(&b[data]), length);
    }
    p = data + length;
    if (round8(length) - length > size - p) return std::nullopt;
    p += round8(length) - length;
  }
  return std::nullopt;
}

// One attribute message (type 0x000C) of `size` bytes at m. 0: another attribute's;
// 1: the one named `want` (with its NUL), a scalar variable-length string, its reference
// in r; -1: the one named, but not that, or damaged.
int attribute_message(file_bytes& f, const std::uint8_t* m, std::uint64_t size,
                      const std::string& want, vlen_ref& r) {
  if (size < 8) return 0;
  const int version = m[0];
  if (version < 1 || version > 3) return 0;
  const bool padded = version == 1;       // version 1 pads each part to 8 bytes
  if (version > 1 && m[1] != 0) return 0; // a shared datatype or dataspace
  const std::uint64_t name_size = le(m + 2, 2), type_size = le(m + 4, 2), space_size = le(m + 6, 2);
  auto span = [&](std::uint64_t n) { return padded ? round8(n) : n; };
  std::uint64_t p = version == 3 ? 9 : 8; // version 3 adds the name's character set
  if (name_size != want.size() || span(name_size) > size - p ||
      std::memcmp(m + p, want.data(), want.size()) != 0)
    return 0;
  p += span(name_size);
  // The datatype: class 9 (variable-length), of type 1 (string).
  if (type_size < 2 || span(type_size) > size - p || (m[p] & 0x0f) != 9 || (m[p + 1] & 0x0f) != 1)
    return -1;
  p += span(type_size);
  // The dataspace: scalar (version 1: no dimensions; version 2: type 0).
  if (space_size < 4 || span(space_size) > size - p) return -1;
  const bool scalar = (m[p] == 1 && m[p + 1] == 0) || (m[p] == 2 && m[p + 3] == 0);
  if (!scalar) return -1;
  p += span(space_size);
  return decode_ref(f, m + p, size - p, r) ? 1 : -1;
}

} // namespace

std::optional<std::string> read_vlen_attribute(hid_t obj, const char* name) {
  file_bytes f(obj);
  H5O_info_t info;
  if (!f.ok() || H5Oget_info2(obj, &info, H5O_INFO_BASIC) < 0) return std::nullopt;
  // A version 1 object header: version, reserved, message count (2), reference count
  // (4), header size (4), padding (4); then messages, and more in continuation blocks.
  bytes b;
  if (!f.read(info.addr, 16, b) || b[0] != 1) return std::nullopt;
  const std::uint64_t messages = le(&b[2], 2);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> blocks{{info.addr + 16, le(&b[8], 4)}};
  const std::string want = std::string(name) + '\0';
  std::uint64_t seen = 0;
  // A header holds at most 2^16 messages; a loop of continuations ends here too.
  for (std::size_t k = 0; k < blocks.size() && k < 1024; ++k) {
    if (!f.read(blocks[k].first, blocks[k].second, b)) return std::nullopt;
    // Each message: type (2), size (2), flags (1), reserved (3), then its body.
    for (std::uint64_t p = 0; seen < messages && 8 <= b.size() - p; ++seen) {
      const std::uint64_t type = le(&b[p], 2), size = le(&b[p + 2], 2), body = p + 8;
      if (size > b.size() - body) return std::nullopt;
      const std::uint8_t* m = &b[body];
      if (type == 0x10 && size >= f.offset_size + f.length_size) {
        blocks.emplace_back(le(m, f.offset_size), le(m + f.offset_size, f.length_size));
      } else if (type == 0x0c) {
        vlen_ref r;
        const int found = attribute_message(f, m, size, want, r);
        if (found < 0) return std::nullopt;
        if (found > 0) return heap_string(f, r);
      }
      p = body + size;
    }
  }
  return std::nullopt;
}

std::optional<std::string> read_vlen_dataset(hid_t ds) {
  file_bytes f(ds);
  const haddr_t at = H5Dget_offset(ds); // contiguous data only
  bytes b;
  vlen_ref r;
  if (!f.ok() || at == HADDR_UNDEF || !f.read(at, 8 + f.offset_size, b) ||
      !decode_ref(f, b.data(), b.size(), r))
    return std::nullopt;
  return heap_string(f, r);
}

} // namespace wenn::h5

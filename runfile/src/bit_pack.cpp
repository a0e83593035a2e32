#include "bit_pack.hpp"

#include <array>
#include <cstring>
#include <utility>

namespace wenn::detail {

bool pack_bits(std::span<const std::uint8_t> v, std::uint8_t* o) {
  const std::size_t n = v.size(), words = n / 8;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < words; ++i) {
    std::uint64_t x;
    std::memcpy(&x, v.data() + 8 * i, 8);
    seen |= x;
    // Byte k of x (0 or 1) lands on bit 56 + k; no two partial products share a bit.
    o[i] = static_cast<std::uint8_t>((x * 0x0102040810204080ULL) >> 56);
  }
  if (n % 8) {
    std::uint8_t last = 0;
    for (std::size_t k = 8 * words; k < n; ++k) {
      seen |= v[k];
      last = static_cast<std::uint8_t>(last | (v[k] & 1u) << (k - 8 * words));
    }
    o[words] = last;
  }
  return (seen & 0xFEFEFEFEFEFEFEFEULL) == 0;
}

bool pack_bits(std::span<const std::uint8_t> v, byte_buffer& out) {
  byte_buffer b((v.size() + 7) / 8);
  if (!pack_bits(v, reinterpret_cast<std::uint8_t*>(b.data()))) return false;
  out = std::move(b);
  return true;
}

void unpack_bits(const std::uint8_t* bits, std::uint64_t first, std::uint64_t n,
                 std::uint8_t* out) {
  static const auto spread = [] {
    std::array<std::uint64_t, 256> t{};
    for (unsigned v = 0; v < 256; ++v)
      for (unsigned k = 0; k < 8; ++k) t[v] |= std::uint64_t{(v >> k) & 1u} << (8 * k);
    return t;
  }();
  std::uint64_t i = first;
  const std::uint64_t end = first + n;
  auto one = [&] { *out++ = static_cast<std::uint8_t>((bits[i / 8] >> (i % 8)) & 1u); };
  for (; i < end && i % 8; ++i) one();
  for (; i + 8 <= end; i += 8, out += 8) std::memcpy(out, &spread[bits[i / 8]], 8);
  for (; i < end; ++i) one();
}

} // namespace wenn::detail

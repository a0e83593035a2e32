#pragma once
// Private to runfile/src: occupancy at one bit a neuron. It comes one byte a neuron,
// almost always 0 or 1; packed to a bit each (least significant first), the writer's
// copy of it touches an eighth of the fresh memory, which is most of what the copy costs.
#include "wenn/engine/buffer.hpp"

#include <cstdint>
#include <span>

namespace wenn::detail {

/// Packs v into out, bit k of byte i being v[8 i + k]. Returns false, leaving `out`
/// alone, if a byte is not 0 or 1.
bool pack_bits(std::span<const std::uint8_t> v, byte_buffer& out);

/// The same into (v.size() + 7) / 8 bytes at `out` (every one of them written, whatever
/// it returns).
bool pack_bits(std::span<const std::uint8_t> v, std::uint8_t* out);

/// Bytes [first, first + n) of what pack_bits packed into bits, into out.
void unpack_bits(const std::uint8_t* bits, std::uint64_t first, std::uint64_t n, std::uint8_t* out);

} // namespace wenn::detail

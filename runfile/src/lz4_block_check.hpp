#pragma once
// Private to runfile/src: one LZ4 block checked before Debian's HDF5 LZ4 plugin hands it
// to LZ4_decompress_fast, which trusts the compressed stream: it reads as many bytes as
// the stream's lengths say, so damage inside a chunk reads and writes past its buffers.
// This only decides whether the block is sound; it decodes nothing.
#include <cstddef>
#include <cstdint>

namespace wenn::h5 {

/// nullptr if the `packed` bytes at `in` are an LZ4 block (token, literals, offset, match
/// per sequence; the last one literals only) that decodes to exactly `size` bytes, every
/// length, literal and offset inside the block and every copy inside the output, under
/// the format's end-of-block rules. Otherwise what is wrong, as a phrase.
const char* lz4_block_fault(const std::uint8_t* in, std::size_t packed, std::size_t size);

} // namespace wenn::h5

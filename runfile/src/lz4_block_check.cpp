// The LZ4 block format (lz4_Block_format.md of the LZ4 project), walked with every
// position compared with the ends of the block and of the output before it is used.
#include "lz4_block_check.hpp"

namespace wenn::h5 {

namespace {
// The end-of-block rules: the last match starts at least 12 bytes before the end of the
// output (MFLIMIT) and ends at least 5 before it (LASTLITERALS). liblz4's decoders,
// fast and safe, refuse blocks that break them, so such a block is refused here.
constexpr std::size_t match_limit = 12, last_literals = 5, min_match = 4;
} // namespace

const char* lz4_block_fault(const std::uint8_t* in, std::size_t n, std::size_t size) {
  std::size_t ip = 0, op = 0; // read and write positions
  // A length's extension bytes (each 255 continues). len stays below size + 256, so it
  // cannot wrap: a length past the output is refused as soon as it is seen.
  auto extend = [&](std::size_t& len) {
    for (;;) {
      if (ip >= n) return false;
      const std::uint8_t b = in[ip++];
      len += b;
      if (len > size) return false;
      if (b != 255) return true;
    }
  };
  for (;;) {
    if (ip >= n) return "ends before its last sequence";
    const unsigned token = in[ip++];
    std::size_t lit = token >> 4;
    if (lit == 15 && !extend(lit)) return "has a literal length past the block";
    if (lit > n - ip) return "has literals past its compressed bytes";
    if (lit > size - op) return "has literals past its size";
    ip += lit;
    op += lit;
    if (size - op < match_limit) {
      // The fast decoder stops here only at the exact end; anything else is damage.
      if (op != size) return "has a match within 12 bytes of its end";
      if (ip != n) return "has bytes after its last sequence";
      return nullptr;
    }
    if (n - ip < 2) return "ends inside a match offset";
    const std::size_t offset = in[ip] | std::size_t{in[ip + 1]} << 8;
    ip += 2;
    // No dictionary or prefix: a match copies from what this block has produced.
    if (offset == 0 || offset > op) return "has a match offset before its start";
    std::size_t match = token & 15;
    if (match == 15 && !extend(match)) return "has a match length past the block";
    match += min_match;
    if (match > size - op || size - op - match < last_literals)
      return "has a match past its size or within its last 5 bytes";
    op += match;
  }
}

} // namespace wenn::h5

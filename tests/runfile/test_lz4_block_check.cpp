// lz4_block_fault (runfile/src/lz4_block_check.hpp) against liblz4 itself: blocks that
// LZ4_compress_default makes are accepted, and of seeded random corruptions of them
// every one accepted decodes with LZ4_decompress_safe to exactly the original size.
// liblz4 is used here only, as the reference; the engine never links it.
#include "lz4_block_check.hpp"

#define LZ4_DISABLE_DEPRECATE_WARNINGS // LZ4_decompress_fast: what the plugin calls
#include <gtest/gtest.h>
#include <lz4.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

using wenn::h5::lz4_block_fault;

namespace {

using bytes = std::vector<std::uint8_t>;

bytes compress(const bytes& raw) {
  bytes out(static_cast<std::size_t>(LZ4_compressBound(static_cast<int>(raw.size()))));
  const int n = LZ4_compress_default(reinterpret_cast<const char*>(raw.data()),
                                     reinterpret_cast<char*>(out.data()),
                                     static_cast<int>(raw.size()), static_cast<int>(out.size()));
  EXPECT_GT(n, 0);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

// Inputs of the kinds a run file's log holds and of the edges of the format: random
// (mostly literals), repetitive (long matches, overlapping ones), sorted int64 values
// (wenn's log), and sizes about the 12- and 5-byte end-of-block limits.
std::vector<bytes> inputs() {
  std::mt19937 rng(1);
  std::vector<bytes> v;
  for (std::size_t size : {1, 4, 5, 11, 12, 13, 17, 64, 300, 4096, 70000, 300000}) {
    bytes random(size), runs(size), repeat(size), sorted(size);
    for (auto& b : random) b = static_cast<std::uint8_t>(rng());
    for (std::size_t i = 0; i < size; ++i) {
      runs[i] = static_cast<std::uint8_t>(i / 700);
      repeat[i] = static_cast<std::uint8_t>("wenn wavefronts "[i % 16] + (rng() % 50 == 0));
      const std::uint64_t x = i / 8 * 3 + rng() % 2;
      sorted[i] = static_cast<std::uint8_t>(x >> (8 * (i % 8)));
    }
    for (auto* b : {&random, &runs, &repeat, &sorted}) v.push_back(*b);
  }
  return v;
}

// What liblz4's safe decoder makes of the block: the decoded size, or negative.
int safe_size(const bytes& block, std::size_t size) {
  bytes out(size);
  return LZ4_decompress_safe(reinterpret_cast<const char*>(block.data()),
                             reinterpret_cast<char*>(out.data()), static_cast<int>(block.size()),
                             static_cast<int>(size));
}

} // namespace

TEST(run_file_lz4_block, blocks_liblz4_makes_are_accepted) {
  for (const auto& raw : inputs()) {
    const bytes block = compress(raw);
    SCOPED_TRACE(std::to_string(raw.size()) + " bytes in " + std::to_string(block.size()));
    const char* fault = lz4_block_fault(block.data(), block.size(), raw.size());
    EXPECT_EQ(fault, nullptr) << fault;
    // Nor does it accept the block for another size, or cut short.
    EXPECT_NE(lz4_block_fault(block.data(), block.size(), raw.size() + 1), nullptr);
    EXPECT_NE(lz4_block_fault(block.data(), block.size(), raw.size() - 1), nullptr);
    EXPECT_NE(lz4_block_fault(block.data(), block.size() - 1, raw.size()), nullptr);
  }
}

TEST(run_file_lz4_block, corrupted_blocks_are_refused_or_decode_exactly) {
  int accepted = 0, refused = 0, safe_only = 0;
  std::uint32_t seed = 1;
  for (const auto& raw : inputs()) {
    const bytes good = compress(raw);
    std::mt19937 rng(seed++);
    for (int k = 0; k < 400; ++k) {
      bytes bad = good;
      // One to four bytes changed (a bit flipped or a byte set), sometimes the end moved.
      const int n = std::uniform_int_distribution<int>(1, 4)(rng);
      for (int j = 0; j < n; ++j) {
        const std::size_t at = rng() % bad.size();
        if (rng() % 2)
          bad[at] = static_cast<std::uint8_t>(bad[at] ^ (1u << (rng() % 8)));
        else
          bad[at] = static_cast<std::uint8_t>(rng());
      }
      if (rng() % 8 == 0) bad.resize(bad.size() + rng() % 5, static_cast<std::uint8_t>(rng()));
      if (rng() % 8 == 0 && bad.size() > 4) bad.resize(bad.size() - rng() % 4);
      const int safe = safe_size(bad, raw.size());
      if (lz4_block_fault(bad.data(), bad.size(), raw.size()) == nullptr) {
        ++accepted;
        ASSERT_EQ(safe, static_cast<int>(raw.size()))
            << raw.size() << " bytes, damage " << k << ": accepted, liblz4 refuses it";
        // And what the plugin runs: the fast decoder reads exactly the block.
        bytes out(raw.size());
        EXPECT_EQ(LZ4_decompress_fast(reinterpret_cast<const char*>(bad.data()),
                                      reinterpret_cast<char*>(out.data()),
                                      static_cast<int>(raw.size())),
                  static_cast<int>(bad.size()));
      } else {
        ++refused;
        safe_only += safe == static_cast<int>(raw.size());
      }
    }
  }
  // Both outcomes met (a changed literal is still a sound block); refused blocks that
  // liblz4's safe decoder takes are those with offset 0 and the like, few.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 100);
  EXPECT_LT(safe_only, refused / 10) << safe_only << " of " << refused;
}

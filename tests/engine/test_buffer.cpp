// The engine's large memory: zeroed_allocator's arrays read as zeros from the start,
// small ones (operator new, which may hand back memory just freed) as large ones (fresh
// mappings), although constructing them writes nothing.
#include "wenn/engine/buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

using namespace wenn;

TEST(buffer, zeroed_arrays_start_at_zero) {
  for (const std::size_t n : {std::size_t{1}, std::size_t{1000}, mapped_from / 4 - 1,
                              mapped_from / 4, std::size_t{3} << 20}) {
    SCOPED_TRACE(n);
    for (int round = 0; round < 3; ++round) {
      std::vector<std::int32_t, zeroed_allocator<std::int32_t>> v(n);
      EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](std::int32_t x) { return x == 0; }));
      std::fill(v.begin(), v.end(), -1); // dirty, for the next round's memory
      std::vector<std::int32_t, zeroed_allocator<std::int32_t>> grown;
      grown.resize(n);
      EXPECT_TRUE(std::all_of(grown.begin(), grown.end(), [](std::int32_t x) { return x == 0; }));
      std::fill(grown.begin(), grown.end(), 7);
    }
  }
}

// clear_nonzero_blocks leaves every value zero whatever was there: single values at block
// edges and in the middle, whole blocks, a short tail, and nothing at all (fixed seed).
TEST(buffer, clear_nonzero_blocks_zeroes_everything) {
  std::mt19937_64 rng(5);
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{16383},
                              std::size_t{16384}, std::size_t{16385}, std::size_t{100000}}) {
    SCOPED_TRACE(n);
    for (int round = 0; round < 20; ++round) {
      std::vector<std::uint8_t, zeroed_allocator<std::uint8_t>> v(n);
      if (n > 0) {
        const int marks = round % 4 == 0 ? 0 : 1 + static_cast<int>(rng() % 5);
        for (int k = 0; k < marks; ++k)
          v[static_cast<std::size_t>(rng() % n)] = static_cast<std::uint8_t>(1 + rng() % 255);
        if (round == 1) v[n - 1] = 9;
        if (round == 2) std::fill(v.begin(), v.end(), 3);
      }
      clear_nonzero_blocks(std::span<std::uint8_t>(v));
      EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](std::uint8_t x) { return x == 0; }));
    }
  }
}

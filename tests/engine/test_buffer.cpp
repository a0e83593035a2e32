// The engine's large memory: zeroed_allocator's arrays read as zeros from the start,
// small ones (operator new, which may hand back memory just freed) as large ones (fresh
// mappings), although constructing them writes nothing.
#include "wenn/engine/buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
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

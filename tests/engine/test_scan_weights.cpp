// Tests for detail::scan_weights, the steppers' look at the weights an update left:
// against the slot-by-slot definition, on random weight vectors of every neighbourhood
// size up to 5 robots' (fixed seed): all zero, one-hot, several non-zero, values above 1,
// one-byte weights (read eight at a time) and two-byte ones (slot by slot).
#include "wenn/engine/field.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace {

struct scan {
  unsigned next = 0, nonzero = 0;
  bool one = true;
  bool operator==(const scan&) const = default;
};

template <class W>
scan by_definition(const std::vector<W>& w) {
  scan r;
  for (std::size_t s = 0; s < w.size(); ++s)
    if (w[s] != W{}) {
      ++r.nonzero;
      r.one = r.one && w[s] == W{1};
      r.next = static_cast<unsigned>(s) + 1;
    }
  return r;
}

template <class W>
void check_random(std::uint32_t seed) {
  std::mt19937 rng(seed);
  int one_hot = 0, several = 0, above = 0, none = 0;
  for (int t = 0; t < 20000; ++t) {
    const int n = std::uniform_int_distribution<int>(1, 242)(rng);
    std::vector<W> w(static_cast<std::size_t>(n), W{});
    const int kind = t % 4;
    if (kind >= 1) w[rng() % w.size()] = W{1};
    if (kind == 2) w[rng() % w.size()] = static_cast<W>(1 + rng() % 3);
    if (kind == 3)
      for (auto& v : w) v = std::bernoulli_distribution(0.02)(rng) ? static_cast<W>(rng()) : W{};
    scan got;
    wenn::detail::scan_weights(w.data(), n, got.next, got.nonzero, got.one);
    const scan want = by_definition(w);
    ASSERT_EQ(got, want) << "t " << t << " n " << n << ": next " << got.next << " / " << want.next
                         << ", nonzero " << got.nonzero << " / " << want.nonzero << ", one "
                         << got.one << " / " << want.one;
    none += want.nonzero == 0;
    one_hot += want.nonzero == 1 && want.one;
    several += want.nonzero > 1;
    above += !want.one;
  }
  // Every case occurred often.
  EXPECT_GT(none, 1000);
  EXPECT_GT(one_hot, 5000);
  EXPECT_GT(several, 1000);
  EXPECT_GT(above, 1000);
}

TEST(scan_weights, one_byte_weights_match_the_definition) {
  check_random<std::uint8_t>(11);
}

TEST(scan_weights, two_byte_weights_match_the_definition) {
  check_random<std::uint16_t>(12);
}

} // namespace

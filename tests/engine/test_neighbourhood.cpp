#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <vector>

using namespace wenn;

namespace {
int k_of(std::span<const int> o) {
  int k = 0;
  for (int v : o) k += v != 0;
  return k;
}
} // namespace

TEST(neighbourhood, sizes_match_section_3_1) {
  EXPECT_EQ(neighbourhood(shape({5, 5}), 1).size(), 4);
  EXPECT_EQ(neighbourhood(shape({5, 5}), 2).size(), 8);
  EXPECT_EQ(neighbourhood(shape({5, 5, 5}), 1).size(), 6);
  EXPECT_EQ(neighbourhood(shape({5, 5, 5}), 2).size(), 18);
  EXPECT_EQ(neighbourhood(shape({5, 5, 5}), 3).size(), 26);
  EXPECT_EQ(neighbourhood(shape({3, 3, 3, 3}), 4).size(), 80);
  EXPECT_THROW(neighbourhood(shape({5, 5}), 0), input_error);
  EXPECT_THROW(neighbourhood(shape({5, 5}), 3), input_error);
}

TEST(neighbourhood, priority_order_is_by_k_then_lexicographic) {
  const neighbourhood h(shape({5, 5}), 2);
  const std::vector<std::vector<int>> want = {{-1, 0},  {0, -1}, {0, 1},  {1, 0},
                                              {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
  ASSERT_EQ(h.size(), 8);
  for (int s = 0; s < h.size(); ++s) {
    const auto o = h.offset(s);
    EXPECT_EQ(std::vector<int>(o.begin(), o.end()), want[static_cast<std::size_t>(s)])
        << "slot " << s;
  }
  for (int d = 1; d <= 4; ++d) {
    std::vector<index_t> dims(static_cast<std::size_t>(d), 3);
    const shape sh(dims);
    for (int k = 1; k <= d; ++k) {
      const neighbourhood n(sh, k);
      std::set<std::vector<int>> distinct;
      for (int s = 0; s < n.size(); ++s) {
        const auto o = n.offset(s);
        EXPECT_LE(k_of(o), k);
        if (s > 0) {
          EXPECT_LE(k_of(n.offset(s - 1)), k_of(o));
        }
        distinct.insert(std::vector<int>(o.begin(), o.end()));
      }
      EXPECT_EQ(static_cast<int>(distinct.size()), n.size());
    }
  }
}

TEST(neighbourhood, borders_and_periodic_wrap) {
  const shape s({4, 5}, {false, true});
  const neighbourhood h(s, 1);
  std::vector<index_t> c = {0, 0};
  // slot order: (-1,0) (0,-1) (0,+1) (+1,0)
  EXPECT_EQ(h.neighbour(s, c, 0), -1); // off the non-periodic x border
  EXPECT_EQ(h.neighbour(s, c, 1), s.linear(std::vector<index_t>{0, 4})); // wraps in y
  EXPECT_EQ(h.neighbour(s, c, 2), s.linear(std::vector<index_t>{0, 1}));
  EXPECT_EQ(h.neighbour(s, c, 3), s.linear(std::vector<index_t>{1, 0}));
  EXPECT_FALSE(h.interior(s, c));
  c = {2, 2};
  EXPECT_TRUE(h.interior(s, c));
  for (int slot = 0; slot < h.size(); ++slot)
    EXPECT_EQ(h.neighbour(s, c, slot), s.linear(c) + h.deltas()[static_cast<std::size_t>(slot)]);
}

// neighbours() (all slots at once, the border tests per axis) against neighbour() (per
// slot), on every neuron of fields of rank 1 to 5 with random extents (1 included) and
// random periodic axes, at every order.
TEST(neighbourhood, all_at_once_equals_slot_by_slot_on_every_neuron) {
  std::srand(5);
  int checked = 0;
  for (int rank = 1; rank <= 5; ++rank)
    for (int trial = 0; trial < 4; ++trial) {
      std::vector<index_t> dims;
      std::vector<bool> periodic;
      for (int a = 0; a < rank; ++a) {
        periodic.push_back(std::rand() % 2 == 0);
        dims.push_back(periodic.back() ? 3 + std::rand() % 3 : 1 + std::rand() % 4);
      }
      const shape s(dims, periodic);
      for (int k = 1; k <= rank; ++k) {
        if (rank == 5 && k >= 3) continue; // 130 and more neighbours: over the 127 supported
        const neighbourhood h(s, k);
        std::vector<index_t> c(static_cast<std::size_t>(rank)),
            all(static_cast<std::size_t>(h.size()));
        for (index_t i = 0; i < s.size(); ++i) {
          s.coords(i, c);
          h.neighbours(s, c, i, all.data());
          for (int slot = 0; slot < h.size(); ++slot) {
            ASSERT_EQ(all[static_cast<std::size_t>(slot)], h.neighbour(s, c, slot))
                << "rank " << rank << " k " << k << " neuron " << i << " slot " << slot;
            ++checked;
          }
        }
      }
    }
  EXPECT_GT(checked, 10000);
}

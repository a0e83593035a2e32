#include "wenn/engine/errors.hpp"
#include "wenn/engine/shape.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace wenn;

TEST(shape, c_order_round_trip) {
  const shape s({4, 3, 5});
  EXPECT_EQ(s.size(), 60);
  EXPECT_EQ(s.stride(2), 1);
  EXPECT_EQ(s.stride(1), 5);
  EXPECT_EQ(s.stride(0), 15);
  std::vector<index_t> c(3);
  for (index_t i = 0; i < s.size(); ++i) {
    s.coords(i, c);
    EXPECT_TRUE(s.contains(c));
    EXPECT_EQ(s.linear(c), i);
  }
  s.coords(15 * 2 + 5 * 1 + 3, c);
  EXPECT_EQ(c, (std::vector<index_t>{2, 1, 3}));
}

TEST(shape, rejects_bad_extents) {
  EXPECT_THROW(shape({}), input_error);
  EXPECT_THROW(shape({3, 0}), input_error);
  EXPECT_THROW(shape({3, 2}, {false, true}), input_error); // periodic needs >= 3
  EXPECT_THROW(shape({3, 3}, {true}), input_error);
  EXPECT_NO_THROW(shape({3, 3}, {false, true}));
}

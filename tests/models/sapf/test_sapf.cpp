// The SAPF equations one by one (eq. 3.9-3.12).
#include "wenn/sapf/sapf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

using namespace wenn::sapf;

TEST(sapf, inhibitory_function_eq_3_11) {
  EXPECT_EQ(inhibit(0), 0);
  EXPECT_EQ(inhibit(-3), 0);
  EXPECT_EQ(inhibit(1), inhibitory_gamma);
  EXPECT_EQ(inhibit(1 << 30), inhibitory_gamma);
  // inhibitory_gamma outweighs any activation a field can hold, so r(.) and U(.) give 0.
  static_assert(inhibitory_gamma + wide{2} * std::numeric_limits<activation>::max() + 127 * 2 < 0);
}

TEST(sapf, ramp_and_step) {
  EXPECT_EQ(ramp(-5), 0);
  EXPECT_EQ(ramp(0), 0);
  EXPECT_EQ(ramp(7), 7);
  EXPECT_EQ(step(-1), 0);
  EXPECT_EQ(step(0), 0);
  EXPECT_EQ(step(3), 1);
}

TEST(sapf, investigatory_functions_eq_3_12_pick_the_first_active) {
  const std::array<activation, 4> X = {0, 5, 0, 5};
  EXPECT_EQ(investigate(X, 1), 0);
  EXPECT_EQ(investigate(X, 2), 5);                    // nothing active before slot 2
  EXPECT_EQ(investigate(X, 3), 0 + inhibitory_gamma); // slot 2 active: inhibited
  EXPECT_EQ(investigate(X, 4), 5 + inhibitory_gamma);
  const std::array<activation, 2> Y = {3, 4};
  EXPECT_EQ(investigate(Y, 1), 3);
  EXPECT_LT(investigate(Y, 2), 0);
}

TEST(sapf, learning_eq_3_10_adapts_one_weight) {
  std::array<weight, 4> w{};
  const std::array<activation, 4> X = {0, 0, 7, 7};
  learn(0, w.data(), X, 0);
  EXPECT_EQ(w, (std::array<weight, 4>{0, 0, 1, 0}));
  // Inhibited (alpha = 1) or already active neurons learn nothing.
  std::array<weight, 4> v{};
  learn(0, v.data(), X, 1);
  EXPECT_EQ(v, (std::array<weight, 4>{}));
  learn(3, v.data(), X, 0);
  EXPECT_EQ(v, (std::array<weight, 4>{}));
}

TEST(sapf, activation_eq_3_9) {
  const std::array<activation, 4> X = {0, 0, 7, 7};
  const std::array<weight, 4> w = {0, 0, 1, 0};
  EXPECT_EQ(activate(0, w.data(), X, 0, 0), 8); // x_j + 1 through the adapted weight
  EXPECT_EQ(activate(0, w.data(), X, 1, 0), 0); // inhibited
  EXPECT_EQ(activate(8, w.data(), X, 0, 0), 8); // active neurons stay
  const std::array<weight, 4> none{};
  EXPECT_EQ(activate(0, none.data(), X, 0, 1), 1); // the excited goal turns 1
  EXPECT_EQ(activate(1, none.data(), X, 0, 1), 1); // and stays 1
}

TEST(sapf, update_learns_then_activates) {
  std::array<weight, 4> w{};
  const std::array<activation, 4> X = {0, 4, 4, 0};
  EXPECT_EQ(model::update(0, w.data(), X, 0, 0), 5);
  EXPECT_EQ(w, (std::array<weight, 4>{0, 1, 0, 0}));
  // A second cycle changes nothing.
  EXPECT_EQ(model::update(5, w.data(), X, 0, 0), 5);
  EXPECT_EQ(w, (std::array<weight, 4>{0, 1, 0, 0}));
}

// Random neighbourhoods: the prefix-sum learning equals the investigatory functions
// evaluated one by one, and an inactive free neuron with an active neighbour always
// activates to one more than its first active neighbour.
TEST(sapf, random_neighbourhoods_match_definitions) {
  std::mt19937 rng(42);
  for (int t = 0; t < 2000; ++t) {
    const int n = std::uniform_int_distribution<int>(1, 26)(rng);
    std::vector<activation> X(static_cast<std::size_t>(n));
    for (auto& v : X)
      v = std::bernoulli_distribution(0.3)(rng) ? std::uniform_int_distribution<int>(1, 1000)(rng)
                                                : 0;
    std::vector<weight> w(static_cast<std::size_t>(n), 0);
    learn(0, w.data(), X, 0);
    int first = -1;
    for (int k = 1; k <= n; ++k) {
      EXPECT_EQ(w[static_cast<std::size_t>(k - 1)], step(investigate(X, k)));
      if (first < 0 && X[static_cast<std::size_t>(k - 1)] > 0) first = k - 1;
    }
    const activation x = activate(0, w.data(), X, 0, 0);
    EXPECT_EQ(x, first < 0 ? 0 : X[static_cast<std::size_t>(first)] + 1);
  }
}

// learn() takes a shortcut where no neighbour is negative (every SAPF field) and the
// prefix sums otherwise: both must give eq. 3.10 as written, w_k + U(I(x + alpha) + V_k),
// for any state: inhibited or not, weights already set, neighbourhoods up to 5 robots'.
TEST(sapf, learning_equals_eq_3_10_for_any_state) {
  std::mt19937 rng(7);
  int shortcut = 0, literal = 0;
  for (int t = 0; t < 20000; ++t) {
    const int n = std::uniform_int_distribution<int>(1, 242)(rng);
    const bool negatives = t % 3 == 0;
    const double p_active = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    std::vector<activation> X(static_cast<std::size_t>(n));
    for (auto& v : X) {
      v = std::bernoulli_distribution(p_active)(rng)
              ? std::uniform_int_distribution<activation>(1, t % 5 == 0 ? 2147483647 : 1000)(rng)
              : 0;
      if (negatives && std::bernoulli_distribution(0.1)(rng))
        v = -std::uniform_int_distribution<activation>(1, 2000)(rng);
    }
    const activation x = t % 4 == 0 ? std::uniform_int_distribution<activation>(-5, 5)(rng) : 0;
    const input alpha = t % 6 == 0 ? static_cast<input>(rng() % 3) : input{0};
    std::vector<weight> w(static_cast<std::size_t>(n));
    for (auto& v : w) v = std::bernoulli_distribution(0.05)(rng) ? static_cast<weight>(rng()) : 0;
    const std::vector<weight> before = w;
    learn(x, w.data(), X, alpha);
    (*std::min_element(X.begin(), X.end()) < 0 ? literal : shortcut)++;
    for (int k = 1; k <= n; ++k) {
      const auto u = static_cast<std::size_t>(k - 1);
      const auto expected =
          static_cast<weight>(before[u] + step(inhibit(wide{x} + alpha) + investigate(X, k)));
      ASSERT_EQ(w[u], expected) << "t " << t << " n " << n << " slot " << k;
    }
  }
  EXPECT_GT(shortcut, 10000);
  EXPECT_GT(literal, 3000);
}

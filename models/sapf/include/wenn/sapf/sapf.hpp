#pragma once
// The simple attractive potential field (SAPF) neuron of the thesis, section 3.3:
// the inhibitory function (3.11), the investigatory functions (3.12), the learning
// equation (3.10) and the activation equation (3.9), each a small pure function, and
// the model struct the engine's steppers run.
//
// Types: activations are int32 (an L1 distance + 1 fits for any field we can hold),
// weights uint8 (the unit step only ever makes one of them 1, so the field holds each
// w_i as its one connection: weight_encoding::adapted_slot), external inputs uint8
// (unit inhibitory input on obstacles, unit excitatory input on the goal). Sums are
// taken in int64 so that gamma plus any activation cannot overflow.
#include "wenn/engine/neuron_model.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

namespace wenn::sapf {

using activation = std::int32_t;
using weight = std::uint8_t;
using input = std::uint8_t;
using wide = std::int64_t;

/// gamma of eq. 3.11: "a large negative constant", large enough that gamma plus the
/// largest possible excitation stays negative, so r(.) and U(.) return 0.
inline constexpr wide inhibitory_gamma = -(wide{1} << 40);

/// Unit ramp r(.) of eq. 3.9.
constexpr wide ramp(wide v) {
  return v > 0 ? v : 0;
}

/// Unit step U(.) of eq. 3.10: 1 for a positive argument, else 0.
constexpr wide step(wide v) {
  return v > 0 ? 1 : 0;
}

/// Inhibitory function I(xi) of eq. 3.11: gamma for xi > 0, 0 otherwise.
constexpr wide inhibit(wide xi) {
  return xi > 0 ? inhibitory_gamma : 0;
}

/// Investigatory function V_k of eq. 3.12 over the neighbours' activations X (k from 1):
/// V_1 = x_{i1}; V_k = x_{ik} + I(sum_{l<k} x_{il}). Positive only for the active
/// neighbour of highest priority.
inline wide investigate(std::span<const activation> X, int k) {
  wide earlier = 0;
  for (int l = 0; l + 1 < k; ++l) earlier += X[static_cast<std::size_t>(l)];
  const wide xk = X[static_cast<std::size_t>(k - 1)];
  return k == 1 ? xk : xk + inhibit(earlier);
}

/// Learning equation 3.10 for all n weights of neuron i:
/// w_{ji} <- w_{ji} + U(I(x_i + alpha_i) + V_k(X)), j = i_k.
inline void learn(activation x, weight* w, std::span<const activation> X, input alpha) {
  const wide self = inhibit(wide{x} + alpha);
  // Where no neighbour's activation is negative (always, in a SAPF field: x only grows
  // from 0), the prefix sum before slot k is positive exactly when an earlier neighbour
  // is active, so self + V_k > 0 for the first active neighbour alone, and for none when
  // self = gamma (gamma + any int32 < 0). The same weights as the loop below, which takes
  // the other inputs, without its chain of 64-bit sums and branches over all n slots.
  activation lowest = 0;
  for (const activation v : X) lowest = std::min(lowest, v);
  if (lowest >= 0) {
    if (self != 0) return;
    const auto first = std::find_if(X.begin(), X.end(), [](activation v) { return v > 0; });
    if (first != X.end()) {
      weight& wk = w[first - X.begin()];
      wk = static_cast<weight>(wk + 1);
    }
    return;
  }
  // V_k is evaluated with a running prefix sum: the same values as investigate(X, k).
  wide earlier = 0;
  for (std::size_t s = 0; s < X.size(); ++s) {
    const wide v = s == 0 ? wide{X[0]} : X[s] + inhibit(earlier);
    w[s] = static_cast<weight>(w[s] + step(self + v));
    earlier += X[s];
  }
}

/// Activation equation 3.9: x_i <- x_i + r(I(x_i + alpha_i) + beta_i + sum_j w_{ji}(x_j + 1)).
inline activation activate(activation x, const weight* w, std::span<const activation> X,
                           input alpha, input beta) {
  wide drive = inhibit(wide{x} + alpha) + beta;
  for (std::size_t s = 0; s < X.size(); ++s) drive += wide{w[s]} * (wide{X[s]} + 1);
  return static_cast<activation>(x + ramp(drive));
}

/// The SAPF neuron as the engine runs it: one cycle learns first (3.10), then activates
/// with the adapted weights (3.9), which is how Figure 3.3 reads: the neighbours of a
/// wavefront adapt their connection and turn active in the same cycle.
struct model {
  using activation_type = activation;
  using weight_type = weight;
  using input_type = input;
  /// Active neurons never change and inactive ones change only next to the last
  /// wavefront (or at the excited goal): I(x_i + alpha_i) = gamma blocks the rest.
  static constexpr bool wavefront_local = true;
  /// A neuron next to the wavefront adapts its connection (eq. 3.10) and turns active
  /// (eq. 3.9) in the same cycle; frozen, it never changes again.
  static constexpr bool turns_active_at_once = true;
  /// Eq. 3.10 sets one weight to 1 where all were 0, once: a slot holds it exactly.
  static constexpr weight_encoding weight_layout = weight_encoding::adapted_slot;

  static constexpr bool is_active(activation x) { return x > 0; }
  /// I(x_i + alpha_i) = gamma (eq. 3.11): the neuron is active or inhibited, and r(.)
  /// and U(.) keep it as it is for good.
  static constexpr bool frozen(activation x, input alpha) { return wide{x} + alpha > 0; }

  static activation update(activation x, weight* w, std::span<const activation> X, input alpha,
                           input beta) {
    learn(x, w, X, alpha);
    return activate(x, w, X, alpha, beta);
  }

  /// The run kernel (engine's run_kernel_model) evaluates eq. 3.10 then 3.9 exactly as
  /// update() does, over a run of interior neurons, in int32 with gamma32 = -2^29 so
  /// that a vector lane holds 8 or 16 neurons. The outputs of U(.) and r(.) depend only
  /// on signs, and gamma32 still outweighs every positive term when n (N + 2) < 2^29:
  /// activations are at most N, sums of n of them at most n N.
  static constexpr std::int32_t gamma32 = -(std::int32_t{1} << 29);
  static constexpr bool run_kernel_fits(int n, std::int64_t neurons) {
    return n >= 1 && std::int64_t{n} * (neurons + 2) < (std::int64_t{1} << 29);
  }
  /// k: the field's connections (0 for none, k for i_k), one per neuron, as uint8 or
  /// uint16 (field::connections). Returns false if some neuron ended with more than one
  /// weight, or one other than 1, non-zero: eq. 3.10 never does that.
  template <class K>
  static bool update_run(const activation* x, activation* y, K* k, const std::int64_t* deltas,
                         int n, const input* alpha, const input* beta, std::int64_t first,
                         std::int64_t len) {
    switch (n) {
    case 4:
      return run_n<4>(x, y, k, deltas, alpha, beta, first, len);
    case 6:
      return run_n<6>(x, y, k, deltas, alpha, beta, first, len);
    case 8:
      return run_n<8>(x, y, k, deltas, alpha, beta, first, len);
    case 18:
      return run_n<18>(x, y, k, deltas, alpha, beta, first, len);
    case 26:
      return run_n<26>(x, y, k, deltas, alpha, beta, first, len);
    default:
      return run_n<0>(x, y, k, deltas, alpha, beta, first, len, n);
    }
  }

private:
  // Chunks of neurons are computed into local buffers first: stores to locals cannot
  // alias the field's arrays, which is what lets the compiler vectorise the loop. N is
  // the neighbourhood size, or 0 for one known only at run time (nn).
  //
  // Aligned to a cache line: the rate of its inner loop moved by 15 % with where an
  // unrelated change left it (3-D sweep, bench_high_rank: 30.5 M updates/s at an
  // address that was a multiple of 64, 25.5 M at one 32 past), so it is not left to chance.
  template <int N, class K>
  [[gnu::aligned(64)]] static bool
  run_n(const activation* x, activation* y, K* k, const std::int64_t* deltas, const input* alpha,
        const input* beta, std::int64_t first, std::int64_t len, int nn = N) {
    constexpr int chunk = 256;
    const int n = N > 0 ? N : nn;
    alignas(64) std::int32_t ybuf[chunk];
    alignas(64) K kbuf[chunk];
    std::int32_t broken = 0; // a neuron left with two non-zero weights, or one above 1
    // The neighbours' rows, one pointer per slot, when n is known here: plain strided
    // loads the compiler vectorises.
    const activation* nb[N > 0 ? N : 1];
    if constexpr (N > 0)
      for (int s = 0; s < N; ++s) nb[s] = x + deltas[s];
    for (std::int64_t c0 = first; c0 < first + len; c0 += chunk) {
      const int m = static_cast<int>(std::min<std::int64_t>(chunk, first + len - c0));
      for (int q = 0; q < m; ++q) {
        const std::int64_t i = c0 + q;
        const std::int32_t xi = x[i];
        const std::int32_t k_old = k[i];
        // I(x_i + alpha_i), eq. 3.11
        const std::int32_t self = xi + alpha[i] > 0 ? gamma32 : 0;
        std::int32_t earlier = 0;
        std::int32_t drive = self + beta[i];
        std::int32_t k_new = 0, nonzero = 0, above = 0;
        for (int s = 0; s < n; ++s) {
          const std::int32_t xs = N > 0 ? nb[s][i] : x[i + deltas[s]];
          // w_{i_s, i}: 1 on the connection, 0 elsewhere (the one-hot w_i)
          const std::int32_t w_old = k_old == s + 1 ? 1 : 0;
          // V_k of eq. 3.12: x_ik, inhibited once an earlier slot is active
          const std::int32_t v = s == 0 ? xs : xs + (earlier > 0 ? gamma32 : 0);
          // eq. 3.10: w += U(I(x_i + alpha_i) + V_k)
          const std::int32_t wk = w_old + (self + v > 0 ? 1 : 0);
          // eq. 3.9: the propagatory term w_ji (x_j + 1)
          drive += wk * (xs + 1);
          earlier += xs;
          k_new = wk != 0 ? s + 1 : k_new;
          nonzero += wk != 0 ? 1 : 0;
          above |= wk > 1 ? 1 : 0;
        }
        broken |= above | (nonzero > 1 ? 1 : 0);
        kbuf[q] = static_cast<K>(k_new);
        // eq. 3.9: x_i + r(...)
        ybuf[q] = xi + (drive > 0 ? drive : 0);
      }
      std::copy(ybuf, ybuf + m, y + c0);
      std::copy(kbuf, kbuf + m, k + c0);
    }
    return broken == 0;
  }
};

static_assert(wavefront_local_model<model>);
static_assert(run_kernel_model<model>);

} // namespace wenn::sapf

#pragma once
// The simple attractive potential field (SAPF) neuron of the thesis, section 3.3:
// the inhibitory function (3.11), the investigatory functions (3.12), the learning
// equation (3.10) and the activation equation (3.9), each a small pure function, and
// the model struct the engine's steppers run.
//
// Types: activations are int32 (an L1 distance + 1 fits for any field we can hold),
// weights uint8 (the unit step only ever makes one of them 1), external inputs uint8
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
  static constexpr weight_encoding run_file_weights = weight_encoding::adapted_slot;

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
  static void update_run(const activation* x, activation* y, weight* w, const std::int64_t* deltas,
                         int n, const input* alpha, const input* beta, std::int64_t first,
                         std::int64_t len) {
    switch (n) {
    case 4:
      return run_n<4>(x, y, w, deltas, alpha, beta, first, len);
    case 6:
      return run_n<6>(x, y, w, deltas, alpha, beta, first, len);
    case 8:
      return run_n<8>(x, y, w, deltas, alpha, beta, first, len);
    case 18:
      return run_n<18>(x, y, w, deltas, alpha, beta, first, len);
    case 26:
      return run_n<26>(x, y, w, deltas, alpha, beta, first, len);
    default:
      break;
    }
    // Other neighbourhood sizes: the scalar update, n not known at compile time.
    std::array<activation, 127> X{};
    for (std::int64_t i = first; i < first + len; ++i) {
      for (int s = 0; s < n; ++s) X[static_cast<std::size_t>(s)] = x[i + deltas[s]];
      y[i] = update(x[i], w + i * n,
                    std::span<const activation>(X.data(), static_cast<std::size_t>(n)), alpha[i],
                    beta[i]);
    }
  }

private:
  // Chunks of neurons are computed into local buffers first: stores to locals cannot
  // alias the field's arrays, which is what lets the compiler vectorise the loop.
  template <int N>
  static void run_n(const activation* x, activation* y, weight* w, const std::int64_t* deltas,
                    const input* alpha, const input* beta, std::int64_t first, std::int64_t len) {
    constexpr int chunk = 256;
    constexpr bool packed = (N == 4 || N == 8) && std::endian::native == std::endian::little;
    using word = std::conditional_t<N == 4, std::uint32_t, std::uint64_t>;
    alignas(64) std::int32_t ybuf[chunk];
    alignas(64) std::uint8_t wbuf[chunk * N]; // neuron-major, as the field
    const activation* nb[N];
    for (int s = 0; s < N; ++s) nb[s] = x + deltas[s];
    for (std::int64_t c0 = first; c0 < first + len; c0 += chunk) {
      const int m = static_cast<int>(std::min<std::int64_t>(chunk, first + len - c0));
      for (int q = 0; q < m; ++q) {
        const std::int64_t i = c0 + q;
        const std::int32_t xi = x[i];
        // I(x_i + alpha_i), eq. 3.11
        const std::int32_t self = xi + alpha[i] > 0 ? gamma32 : 0;
        std::int32_t earlier = 0;
        std::int32_t drive = self + beta[i];
        // Slot s with old weight w_old: returns the new weight and adds slot s's terms.
        auto slot = [&](int s, std::int32_t w_old) {
          const std::int32_t xs = nb[s][i];
          // V_k of eq. 3.12: x_ik, inhibited once an earlier slot is active
          const std::int32_t v = s == 0 ? xs : xs + (earlier > 0 ? gamma32 : 0);
          // eq. 3.10: w += U(I(x_i + alpha_i) + V_k)
          const std::int32_t wk = w_old + (self + v > 0 ? 1 : 0);
          // eq. 3.9: the propagatory term w_ji (x_j + 1)
          drive += wk * (xs + 1);
          earlier += xs;
          return wk;
        };
        if constexpr (packed) {
          // The N weights of neuron i as one word (byte s = slot s): one lane per neuron
          // where N separate byte loads would not vectorise.
          word in;
          std::memcpy(&in, w + i * N, sizeof in);
          word out = 0;
          for (int s = 0; s < N; ++s) {
            const std::int32_t wk = slot(s, static_cast<std::int32_t>((in >> (8 * s)) & 0xff));
            out |= static_cast<word>(wk & 0xff) << (8 * s);
          }
          std::memcpy(wbuf + q * N, &out, sizeof out);
        } else {
          for (int s = 0; s < N; ++s)
            wbuf[q * N + s] = static_cast<std::uint8_t>(slot(s, w[i * N + s]));
        }
        // eq. 3.9: x_i + r(...)
        ybuf[q] = xi + (drive > 0 ? drive : 0);
      }
      std::copy(ybuf, ybuf + m, y + c0);
      std::copy(wbuf, wbuf + m * N, w + c0 * N);
    }
  }
};

static_assert(wavefront_local_model<model>);
static_assert(run_kernel_model<model>);

} // namespace wenn::sapf

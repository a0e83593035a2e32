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

#include <cstdint>
#include <span>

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

  static constexpr bool is_active(activation x) { return x > 0; }

  static activation update(activation x, weight* w, std::span<const activation> X, input alpha,
                           input beta) {
    learn(x, w, X, alpha);
    return activate(x, w, X, alpha, beta);
  }
};

static_assert(wavefront_local_model<model>);

} // namespace wenn::sapf

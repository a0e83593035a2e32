#pragma once
// A wavefront-local model unlike SAPF, shared by the stepper, run-file and replay tests.
// It reaches the event stepper's paths that SAPF never takes: every active neighbour's
// weight grows by 1 .. 3 (several non-zero weights, and weights other than 1); the
// weights a neuron starts with count once a neighbour is active (non-zero weights on
// neurons the run has not reached); and an inhibitory input below 200 does not freeze a
// neuron but adds to its activation (the value of an input on a neuron the stepper
// evaluates). Its weights are not one-hot, so the run file stores them dense. A is the
// activation type, so that a test can hold the run file to a type other than SAPF's.
#include "wenn/engine/field.hpp"
#include "wenn/engine/neuron_model.hpp"

#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace wenn::test {

template <class A>
struct basic_spreading_model {
  using activation_type = A;
  using weight_type = std::uint8_t;
  using input_type = std::uint8_t;
  static constexpr bool wavefront_local = true;
  static constexpr bool turns_active_at_once = true; // best + alpha > 0 next to the wave
  static constexpr weight_encoding weight_layout = weight_encoding::dense;
  static constexpr bool is_active(A x) { return x > 0; }
  static constexpr bool frozen(A x, std::uint8_t alpha) { return x > 0 || alpha >= 200; }
  static A update(A x, std::uint8_t* w, std::span<const A> X, std::uint8_t alpha,
                  std::uint8_t beta) {
    if (frozen(x, alpha)) return x;
    A best = 0;
    for (std::size_t s = 0; s < X.size(); ++s)
      if (X[s] > 0) {
        w[s] = static_cast<std::uint8_t>(w[s] + 1 + s % 3);
        best = std::max<A>(best, static_cast<A>(X[s] + w[s]));
      }
    return static_cast<A>(x + beta + (best > 0 ? best + alpha : 0));
  }
};

using spreading_model = basic_spreading_model<std::int32_t>;

/// Inputs for a spreading_model field at rest: obstacles (occupancy 1) frozen by an
/// inhibitory input of 200 or more, a third of the other neurons with one below 200
/// (which adds to their activation), and the goal excited by 1 to 9.
template <class M>
void spreading_inputs(field<M>& f, const std::vector<std::uint8_t>& occupancy, index_t goal,
                      std::uint64_t seed) {
  std::mt19937_64 r(seed);
  auto alpha = f.inhibitory();
  for (std::size_t i = 0; i < alpha.size(); ++i)
    alpha[i] =
        static_cast<std::uint8_t>(occupancy[i] ? 200 + r() % 56 : (r() % 3 == 0 ? r() % 200 : 0));
  alpha[static_cast<std::size_t>(goal)] = 0;
  f.excitatory()[static_cast<std::size_t>(goal)] = static_cast<std::uint8_t>(1 + r() % 9);
}

} // namespace wenn::test

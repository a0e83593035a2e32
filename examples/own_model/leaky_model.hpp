#pragma once
// A leaky neuron: a model of one's own, not SAPF, that the engine runs unchanged.
//
// A neuron next to the wave receives a fraction `leak` of each active neighbour's
// activation and turns active with the strongest of them, unless even that is below
// `threshold`: then it stays at rest, and the wave dies out there. A source (non-zero
// excitatory input beta) turns active at once with activation beta. So activation falls
// as leak^d with the distance d from a source, and each source reaches only so far
// (log(threshold / beta) / log(leak) cells). Its weights are graded, not one-hot: w_s is
// what neighbour s delivered (leak times its activation) when the neuron turned active,
// 0 for a neighbour still at rest then. An inhibitory input (obstacle) keeps a neuron at
// rest for good.
//
// What the engine asks (wenn/engine/neuron_model.hpp): the three types, is_active,
// update, and the promise turns_active_at_once (a neuron changes only in the cycle it
// turns active: update leaves a neuron at rest, weights untouched, until it does, and
// an active one as it is). wavefront_local and frozen let the event stepper run it.
#include "wenn/engine/neuron_model.hpp"

#include <cstdint>
#include <span>

namespace own {

struct leaky_model {
  using activation_type = float;
  using weight_type = float;
  using input_type = std::uint8_t;

  /// The fraction of a neighbour's activation that arrives.
  static constexpr float leak = 0.9f;
  /// The least activation a neuron turns active with.
  static constexpr float threshold = 0.05f;

  static constexpr bool turns_active_at_once = true;
  // A neuron changes only when a neighbour has just turned active (or it is a source),
  // and active or inhibited neurons never change: what the event stepper needs.
  static constexpr bool wavefront_local = true;
  // Graded weights: the field holds each neuron's whole weight vector (and so does a run
  // file, as float32).
  static constexpr wenn::weight_encoding weight_layout = wenn::weight_encoding::dense;

  static constexpr bool is_active(float x) { return x > 0.0f; }
  static constexpr bool frozen(float x, std::uint8_t alpha) { return x > 0.0f || alpha != 0; }

  /// One cycle of one neuron: x its activation, w its n weights (updated in place), X the
  /// neighbours' activations of the cycle before (0 for a neighbour off the grid), alpha
  /// and beta its inhibitory and excitatory input. A pure function of its arguments.
  static float update(float x, float* w, std::span<const float> X, std::uint8_t alpha,
                      std::uint8_t beta) {
    if (frozen(x, alpha)) return x;
    if (beta != 0) return static_cast<float>(beta);
    float best = 0.0f;
    for (const float v : X)
      if (v > best) best = v;
    const float arriving = leak * best;
    // Below the threshold nothing changes, not even the weights: the neuron stays at
    // rest exactly as it was, so evaluating it again (the sweep does) changes nothing.
    if (!(arriving >= threshold)) return x;
    for (std::size_t s = 0; s < X.size(); ++s) w[s] = is_active(X[s]) ? leak * X[s] : 0.0f;
    return arriving;
  }
};

static_assert(wenn::neuron_model<leaky_model> && wenn::wavefront_local_model<leaky_model>);

} // namespace own

#pragma once
// What both steppers use to walk a field: a neuron's neighbour activations, and the
// chunked parallel passes over every neuron that a run makes besides its cycles.
#include "wenn/engine/execution.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/shape.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

namespace wenn::detail {

/// The most axes a field may have: coordinates live in fixed arrays of this size.
inline constexpr int max_rank = 16;

/// Neighbour activations of neuron i at coords c, read from x (absent = resting).
template <class A>
inline void gather(const shape& sh, const neighbourhood& hood, std::span<const A> x, index_t i,
                   std::span<const index_t> c, bool interior, A* out) {
  const int n = hood.size();
  const auto d = hood.deltas();
  if (interior) {
    for (int s = 0; s < n; ++s)
      out[s] = x[static_cast<std::size_t>(i + d[static_cast<std::size_t>(s)])];
  } else {
    std::array<index_t, max_neighbours> js;
    hood.neighbours(sh, c, i, js.data());
    for (int s = 0; s < n; ++s) {
      const index_t j = js[static_cast<std::size_t>(s)];
      out[s] = j < 0 ? A{} : x[static_cast<std::size_t>(j)];
    }
  }
}

/// The passes over every neuron that a run makes besides its cycles go in chunks of
/// 2^20 neurons, in parallel: chunks_of(n) of them.
inline constexpr index_t chunk_neurons = index_t{1} << 20;
inline std::size_t chunks_of(index_t n) {
  return static_cast<std::size_t>((n + chunk_neurons - 1) / chunk_neurons);
}

/// body(b, i0, i1) for chunk b = [i0, i1) of [0, n), b in [0, chunks_of(n)), in parallel.
template <class Body>
void for_each_chunk(const execution_context& ctx, index_t n, Body&& body) {
  ctx.for_each_block(chunks_of(n), [&](std::size_t b) {
    const index_t i0 = static_cast<index_t>(b) * chunk_neurons;
    body(b, i0, std::min(n, i0 + chunk_neurons));
  });
}

} // namespace wenn::detail

#pragma once
// The event stepper's byte per neuron (its "cell"): all it asks of a neuron besides x.
// The low five bits are marks: frozen (by M::frozen, kept up to date as neurons change),
// found already this cycle, on a border or a wrap (its neighbours are not i + delta;
// precomputed so that no neuron needs a division), and whether each external input is
// non-zero (the values are read from the field only then: at the goal, or on an obstacle
// that is not frozen). The top three bits are the neuron's weight code.
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/shape.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace wenn::detail::cell {

inline constexpr unsigned frozen = 1, seen = 2, border = 4, alpha = 8, beta = 16;

// Weight codes, the top three bits of a cell. A run changes the weights of the neurons
// it evaluates, and in the SAPF model eq. 3.10 makes exactly one of them 1 where all
// were 0: the code keeps that in the cell, and w is written once, in order, when the run
// ends (flush_weights), instead of a cache miss per neuron mid-run.
//   0           all weights 0, in the field as well (or a frozen neuron, never
//               evaluated, whose weights the field holds);
//   1 .. 6      weight code - 1 is 1 and the others 0; the field still holds zeros (a
//               one-hot field's connection: the code is the connection k itself);
//   in_field    anything else: the field holds the weights, read and written there.
inline constexpr unsigned code_shift = 5, in_field = 7;
inline constexpr unsigned code_mask = in_field << code_shift;

/// Sets the border mark on every neuron whose coordinates are not interior (see
/// interior_coordinate): the first and last index of each axis, walked as slabs so that
/// no division is needed.
inline void mark_borders(const shape& sh, std::uint8_t* cells) {
  for (int a = 0; a < sh.rank(); ++a) {
    const index_t stride = sh.stride(a), dim = sh.dim(a);
    const index_t outer = sh.size() / (stride * dim); // slabs before axis a
    for (index_t o = 0; o < outer; ++o)
      for (const index_t c : {index_t{0}, dim - 1}) {
        const index_t base = (o * dim + c) * stride;
        for (index_t i = base; i < base + stride; ++i) cells[i] |= border;
      }
  }
}

/// The weight codes of neurons [i0, i1) into w, the field's weights (n = NN per neuron,
/// or n when NN is 0). Every weight of [i0, i1) rewritten, without a branch: with n
/// known, the compiler vectorises this; codes are unpredictable where obstacles are
/// random.
template <int NN, class W>
inline void flush_weights(const std::uint8_t* cells, W* w, index_t n_runtime, index_t i0,
                          index_t i1) noexcept {
  const index_t n = NN > 0 ? NN : n_runtime;
  if constexpr ((NN == 4 || NN == 8) && sizeof(W) == 1 &&
                std::endian::native == std::endian::little) {
    // A neuron's weights as one word, rewritten whole where it has a one-hot code (its
    // weights in the field are all 0 then), as it was elsewhere: a loop without
    // branches the compiler vectorises. Byte s of the word is slot s.
    using word = std::conditional_t<NN == 4, std::uint32_t, std::uint64_t>;
    const std::uint8_t* __restrict cr = cells;
    std::byte* __restrict wb = reinterpret_cast<std::byte*>(w);
    for (index_t i = i0; i < i1; ++i) {
      const unsigned code = cr[i] >> code_shift;
      const bool one_hot = code - 1u < in_field - 1u; // 1 .. in_field - 1
      word v;
      std::memcpy(&v, wb + i * NN, sizeof v);
      // (The modulo only keeps the shift defined where the code is not one-hot.)
      v = one_hot ? word{1} << (8 * (code - 1) % (8 * sizeof(word))) : v;
      std::memcpy(wb + i * NN, &v, sizeof v);
    }
    return;
  }
  for (index_t i = i0; i < i1; ++i) {
    const unsigned code = cells[i] >> code_shift;
    const bool one_hot = code - 1u < in_field - 1u; // 1 .. in_field - 1
    const index_t slot = static_cast<index_t>(code) - 1;
    if (one_hot) w[i * n + slot] = W{1};
  }
}

/// The weight codes of neurons [i0, i1) into a one-hot field's connections k (0 for
/// none, k for i_k, which a code 1 .. 6 is as it stands); a connection the field holds
/// (code in_field) or none (0) stays. Without a branch, vectorised.
template <class K>
inline void flush_connections(const std::uint8_t* cells, K* k, index_t i0, index_t i1) noexcept {
  const std::uint8_t* __restrict cr = cells;
  K* __restrict kr = k;
  for (index_t i = i0; i < i1; ++i) {
    const unsigned code = cr[i] >> code_shift;
    const bool one_hot = code - 1u < in_field - 1u; // 1 .. in_field - 1
    kr[i] = one_hot ? static_cast<K>(code) : kr[i];
  }
}

} // namespace wenn::detail::cell

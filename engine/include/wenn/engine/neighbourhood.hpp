#pragma once
// The neighbourhood v_i of section 3.1: every k-neighbour of a neuron with k <= K, where
// a k-neighbour differs by one in exactly k coordinates. The slots i_1..i_n are kept in
// one fixed priority order for the whole field (the investigatory functions, eq. 3.12,
// prefer i_1): first by k, then lexicographically by offset, axis 0 most significant,
// with -1 before +1. In 2-D with K = 1 that is (-1,0), (0,-1), (0,+1), (+1,0).
#include "wenn/engine/shape.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace wenn {

/// Largest neighbourhood we support: 3^6 - 1, the full order-1 neighbourhood of a
/// 6-axis field (a coordination space of 6 robots). The bound is the steppers' stack
/// arrays of one neuron's neighbour activations and decoded weights (docs/ARCHITECTURE.md);
/// the storage holds any n (connections of 1 or 2 bytes, connection_bytes).
inline constexpr int max_neighbours = 728;

/// Whether coordinate c on an axis of extent dim is interior: c - 1 and c + 1 both lie on
/// the axis, so every neighbour offset of +-1 there needs no border or wrap handling.
/// The one definition the neighbourhood and both steppers use.
inline bool interior_coordinate(index_t c, index_t dim) {
  return c >= 1 && c <= dim - 2;
}

class neighbourhood {
public:
  /// K in [1, rank]. K = 1: 2d neighbours; K = rank: 3^d - 1.
  neighbourhood(const shape& s, int k);

  int order() const { return k_; }
  /// n, the connectivity of the field.
  int size() const { return static_cast<int>(deltas_.size()); }
  /// Offset of slot s, rank() entries in {-1, 0, +1}.
  std::span<const int> offset(int slot) const {
    return {offsets_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(rank_),
            static_cast<std::size_t>(rank_)};
  }
  /// Linear-index difference of slot s for a neuron away from every border.
  std::span<const index_t> deltas() const { return deltas_; }

  /// Neighbour in slot s of the neuron at coords, wrapping periodic axes; -1 when the
  /// neighbour falls off a non-periodic border.
  index_t neighbour(const shape& sh, std::span<const index_t> coords, int slot) const;
  /// Every neighbour of neuron i at coords, in slot order, into out[0 .. size()): the
  /// same as neighbour() for each slot, with the border tests made once per axis
  /// rather than once per slot and axis (a high-rank field, such as a coordination
  /// space, has most of its neurons on some border and hundreds of slots).
  void neighbours(const shape& sh, std::span<const index_t> coords, index_t i, index_t* out) const;
  /// True when every neighbour of coords is i + deltas()[s], with no border or wrap.
  bool interior(const shape& sh, std::span<const index_t> coords) const {
    for (int a = 0; a < rank_; ++a)
      if (!interior_coordinate(coords[static_cast<std::size_t>(a)], sh.dim(a))) return false;
    return true;
  }

  /// Text for the run file, e.g. "k<=1".
  std::string describe() const { return "k<=" + std::to_string(k_); }

private:
  int rank_ = 0;
  int k_ = 0;
  std::vector<int> offsets_;
  std::vector<index_t> deltas_;
  std::vector<std::uint32_t> down_, up_; ///< per slot: the axes its offset is -1 / +1 on
};

} // namespace wenn

#pragma once
// A field split into slabs along axis 0, one per process (docs/ARCHITECTURE.md, "Over
// several processes"). Axis 0 is the slowest in C order, so a slab is one contiguous
// range of linear indices, and a neighbour's delta is the same in a slab as in the whole
// field. Every neighbourhood here reaches one step along each axis (section 3.1), so a
// slab needs one halo row on each side that has a neighbour: the row below its first
// and the row above its last, wrapping where axis 0 is periodic. Pure arithmetic, no
// communication: every process computes every slab alike.
#include "wenn/engine/shape.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace wenn {

/// The neurons a stepper evaluates, [lo, hi) (hi < 0: to the end): a slab's owned
/// neurons, when the field is one slab of a whole one of whole_neurons (< 0: the field is
/// the whole). The others, its halo, change only when the stepper is told (inject).
struct owned_range {
  index_t lo = 0;
  index_t hi = -1;
  index_t whole_neurons = -1;
};

/// Row bounds of `parts` slabs: slab p owns rows [bounds[p], bounds[p + 1]). Rows go to
/// slabs so that each slab's share of the rows' weights (the work a row costs: its free
/// neurons for the event stepper, its neurons for the sweep) is as even as whole rows
/// allow; a slab may own no row when there are more slabs than rows.
std::vector<index_t> partition_rows(std::span<const index_t> row_weights, int parts);

/// One slab of a field of shape `whole`, with its halo rows.
class slab {
public:
  /// Slab `part` of the bounds partition_rows gave.
  slab(const shape& whole, std::span<const index_t> bounds, int part);

  index_t first_row() const { return first_; }
  index_t end_row() const { return end_; }
  bool empty() const { return end_ == first_; }
  /// Whether the slab holds every row: it then is the whole field, without halos, its
  /// periodic axes as they are.
  bool whole() const { return whole_; }
  /// A halo row below the first owned row (it holds global row first_row() - 1, wrapped)
  /// and above the last (end_row(), wrapped).
  bool low_halo() const { return low_; }
  bool high_halo() const { return high_; }
  index_t row_size() const { return row_size_; }

  /// The slab's own grid: its owned rows with the halo rows around them, axis 0 never
  /// periodic (the halos carry the wrap) unless the slab is whole.
  const shape& local_shape() const { return local_; }
  /// Local indices of the owned neurons: [owned_lo(), owned_hi()).
  index_t owned_lo() const { return low_ ? row_size_ : 0; }
  index_t owned_hi() const { return owned_lo() + (end_ - first_) * row_size_; }
  /// Local index of the first neuron of the low and the high halo row.
  index_t low_halo_at() const { return 0; }
  index_t high_halo_at() const { return owned_hi(); }

  /// The global row local row r holds.
  index_t global_row(index_t r) const;
  /// An owned neuron's index in the whole field, and back.
  index_t to_global(index_t local) const { return local - owned_lo() + first_ * row_size_; }
  index_t to_local(index_t global) const { return global - first_ * row_size_ + owned_lo(); }
  /// Every local index holding neuron `global` (a halo row and an owned one never hold
  /// the same row; two halo rows may, on a periodic axis 0 of few rows).
  std::vector<index_t> locals_of(index_t global) const;

private:
  index_t rows_ = 0, row_size_ = 0, first_ = 0, end_ = 0;
  bool whole_ = false, low_ = false, high_ = false;
  shape local_{{1}};
};

/// Whom slab `part` exchanges halo rows with, each cycle: the slab that owns its low
/// halo row (and takes this slab's first row as its high halo), and the one that owns its
/// high halo row (and takes this slab's last row as its low halo); -1 where there is no
/// such halo. The same slab may be both (two slabs on a periodic axis 0).
struct halo_peers {
  int below = -1; ///< owns global row first_row - 1
  int above = -1; ///< owns global row end_row
};
halo_peers peers_of(std::span<const index_t> bounds, int part, bool periodic_axis0);

} // namespace wenn

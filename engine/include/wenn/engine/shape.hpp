#pragma once
// The n-dimensional grid a field lives on: its extent per axis and which axes wrap
// around (theta is periodic). Linear indices are C-order over dims: the last axis is
// contiguous, as in the run file.
#include <cstdint>
#include <span>
#include <vector>

namespace wenn {

using index_t = std::int64_t;

class shape {
public:
  /// dims: extent of each axis (each >= 1); periodic: one flag per axis (empty = none).
  /// A periodic axis needs at least 3 cells, so that its -1 and +1 neighbours differ.
  shape(std::vector<index_t> dims, std::vector<bool> periodic = {});

  int rank() const { return static_cast<int>(dims_.size()); }
  const std::vector<index_t>& dims() const { return dims_; }
  index_t dim(int axis) const { return dims_[static_cast<std::size_t>(axis)]; }
  bool periodic(int axis) const { return periodic_[static_cast<std::size_t>(axis)]; }
  const std::vector<bool>& periodic_flags() const { return periodic_; }
  /// Number of neurons, the product of dims.
  index_t size() const { return size_; }
  /// Distance in linear index between neighbours along an axis.
  index_t stride(int axis) const { return strides_[static_cast<std::size_t>(axis)]; }

  bool contains(std::span<const index_t> coords) const;
  index_t linear(std::span<const index_t> coords) const;
  /// Writes the coordinates of linear index i into out (size rank()).
  void coords(index_t i, std::span<index_t> out) const;

private:
  std::vector<index_t> dims_;
  std::vector<bool> periodic_;
  std::vector<index_t> strides_;
  index_t size_ = 0;
};

} // namespace wenn

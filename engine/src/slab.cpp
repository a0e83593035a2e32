#include "wenn/engine/slab.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <string>

namespace wenn {

std::vector<index_t> partition_rows(std::span<const index_t> row_weights, int parts) {
  if (parts < 1) throw logic_error("partition_rows: fewer than one part");
  const auto rows = static_cast<index_t>(row_weights.size());
  std::vector<index_t> prefix(row_weights.size() + 1, 0);
  for (std::size_t r = 0; r < row_weights.size(); ++r) {
    if (row_weights[r] < 0) throw logic_error("partition_rows: a negative weight");
    prefix[r + 1] = prefix[r] + row_weights[r];
  }
  const index_t total = prefix.back();
  std::vector<index_t> bounds(static_cast<std::size_t>(parts) + 1, rows);
  bounds[0] = 0;
  for (int p = 1; p < parts; ++p) {
    const auto up = static_cast<std::size_t>(p);
    if (total == 0) {
      bounds[up] = rows * p / parts; // no weights: equal widths
      continue;
    }
    // The boundary whose prefix lies nearest to p / parts of the total; ties go low.
    // In units of total / parts, so that the comparison stays in integers.
    const index_t target = total * p;
    auto r = static_cast<index_t>(
        std::lower_bound(prefix.begin(), prefix.end(), (target + parts - 1) / parts) -
        prefix.begin());
    r = std::min(r, rows);
    if (r > 0 && target - prefix[static_cast<std::size_t>(r - 1)] * parts <=
                     prefix[static_cast<std::size_t>(r)] * parts - target)
      --r;
    bounds[up] = std::clamp(r, bounds[up - 1], rows);
  }
  return bounds;
}

slab::slab(const shape& whole, std::span<const index_t> bounds, int part) {
  if (part < 0 || static_cast<std::size_t>(part) + 1 >= bounds.size())
    throw logic_error("slab: part " + std::to_string(part) + " out of range");
  rows_ = whole.dim(0);
  row_size_ = whole.size() / rows_;
  first_ = bounds[static_cast<std::size_t>(part)];
  end_ = bounds[static_cast<std::size_t>(part) + 1];
  if (first_ < 0 || end_ < first_ || end_ > rows_) throw logic_error("slab: bounds out of order");
  whole_ = first_ == 0 && end_ == rows_;
  if (whole_) {
    local_ = whole;
    return;
  }
  if (empty()) return;
  const bool wraps = whole.periodic(0);
  low_ = first_ > 0 || wraps;
  high_ = end_ < rows_ || wraps;
  std::vector<index_t> dims = whole.dims();
  dims[0] = (end_ - first_) + (low_ ? 1 : 0) + (high_ ? 1 : 0);
  std::vector<bool> periodic = whole.periodic_flags();
  periodic[0] = false;
  local_ = shape(std::move(dims), std::move(periodic));
}

index_t slab::global_row(index_t r) const {
  return ((first_ - (low_ ? 1 : 0) + r) % rows_ + rows_) % rows_;
}

std::vector<index_t> slab::locals_of(index_t global) const {
  std::vector<index_t> out;
  if (empty()) return out;
  const index_t row = global / row_size_, within = global % row_size_;
  const index_t local_rows = local_.dim(0);
  for (index_t r = 0; r < local_rows; ++r)
    if (global_row(r) == row) out.push_back(r * row_size_ + within);
  return out;
}

halo_peers peers_of(std::span<const index_t> bounds, int part, bool periodic_axis0) {
  const int parts = static_cast<int>(bounds.size()) - 1;
  const index_t rows = bounds.back();
  const auto owner = [&](index_t row) {
    row = (row % rows + rows) % rows;
    for (int p = 0; p < parts; ++p)
      if (bounds[static_cast<std::size_t>(p)] <= row &&
          row < bounds[static_cast<std::size_t>(p) + 1])
        return p;
    return -1;
  };
  halo_peers h;
  const index_t first = bounds[static_cast<std::size_t>(part)];
  const index_t end = bounds[static_cast<std::size_t>(part) + 1];
  if (first == end || (first == 0 && end == rows)) return h; // empty, or whole: no halos
  if (first > 0 || periodic_axis0) h.below = owner(first - 1);
  if (end < rows || periodic_axis0) h.above = owner(end);
  return h;
}

} // namespace wenn

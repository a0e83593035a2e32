#pragma once
// Private to runfile/src: blocks of a C-order array that are both one hyperslab and one
// run of elements, so the writer can hand an array to HDF5 a buffer at a time.
#include "hdf5_detail.hpp"

#include <hdf5.h>

#include <span>
#include <vector>

namespace wenn::h5 {

/// A piece of a C-order array that is both one hyperslab and one run of elements
/// [first, first + n): leading indices fixed, a range along one axis, trailing axes whole.
struct block {
  std::vector<hsize_t> start, count;
  hsize_t first = 0, n = 0;
};

/// The block of at most `limit` (>= 1) elements that starts at element `pos`, blocks
/// being taken in order from element 0.
block block_at(std::span<const hsize_t> dims, hsize_t limit, hsize_t pos);

/// Writes block b of dataset ds from data (b.n elements of type); throws on failure.
void write_block(hid_t ds, hid_t type, const block& b, const void* data, const char* what);

} // namespace wenn::h5

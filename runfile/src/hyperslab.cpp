#include "hyperslab.hpp"

#include "h5_write.hpp"

#include <algorithm>

namespace wenn::h5 {

block block_at(std::span<const hsize_t> dims, hsize_t limit, hsize_t pos) {
  const std::size_t r = dims.size();
  std::vector<hsize_t> inner(r, 1); // elements per step along each axis
  for (std::size_t a = r - 1; a > 0; --a) inner[a - 1] = inner[a] * dims[a];
  std::size_t ax = 0;
  while (inner[ax] > limit) ++ax; // inner[r - 1] == 1
  const hsize_t step = std::min(dims[ax], limit / inner[ax]);
  block b;
  b.first = pos;
  b.start.assign(r, 0);
  b.count.assign(dims.begin(), dims.end());
  hsize_t q = pos / inner[ax];
  for (std::size_t a = ax + 1; a-- > 0;) {
    b.start[a] = q % dims[a];
    q /= dims[a];
    if (a < ax) b.count[a] = 1;
  }
  b.count[ax] = std::min(step, dims[ax] - b.start[ax]);
  b.n = b.count[ax] * inner[ax];
  return b;
}

void write_block(hid_t ds, hid_t type, const block& b, const void* data, const char* what) {
  handle fs(check(H5Dget_space(ds), what), H5Sclose);
  check(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, b.start.data(), nullptr, b.count.data(),
                            nullptr),
        what);
  // The memory space has the block's shape: against a chunked dataset, a 1-D one makes
  // HDF5 1.10 map the selection to chunks element by element (ten times slower).
  handle ms(
      check(H5Screate_simple(static_cast<int>(b.count.size()), b.count.data(), nullptr), what),
      H5Sclose);
  check(H5Dwrite(ds, type, ms.get(), fs.get(), H5P_DEFAULT, data), what);
}

} // namespace wenn::h5

#include "field_checks.hpp"

#include <algorithm>

namespace wenn::h5 {

field_checks::field_checks(std::string file, const std::string& field)
    : file_(std::move(file)), where_("/fields/" + field) {}

void field_checks::fail(const std::string& what) const {
  throw run_file_error(file_ + ": " + where_ + what);
}

field_meta field_checks::read_meta(hid_t group) const {
  return attributes(group, file_ + ": " + where_).field();
}

index_t field_checks::size_of(const field_meta& m) const {
  if (m.dims.empty()) fail(": attribute 'dims' is empty");
  index_t size = 1;
  for (const auto d : m.dims) {
    if (d < 1 || size > (index_t{1} << 40) / d) fail(": attribute 'dims' is out of range");
    size *= d;
  }
  return size;
}

handle field_checks::open_dataset(hid_t group, const std::string& path) const {
  if (!exists(group, path)) fail("/" + path + " is missing");
  handle ds(H5Dopen2(group, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds) fail("/" + path + " cannot be opened");
  return ds;
}

std::vector<hsize_t> field_checks::extent(hid_t ds) {
  handle sp(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(sp.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(sp.get(), dims.data(), nullptr);
  return dims;
}

void field_checks::check_shape(hid_t ds, const field_meta& m, const char* what) const {
  if (extent(ds) != std::vector<hsize_t>(m.dims.begin(), m.dims.end()))
    fail(std::string("/") + what + ": shape does not match the dims attribute");
}

index_t field_checks::check_log_extents(hid_t neurons, hid_t offsets, const field_meta& m) const {
  const auto ne = extent(neurons);
  const auto oe = extent(offsets);
  if (ne.size() != 1 || oe.size() != 1 || m.cycles < 0 ||
      oe[0] != static_cast<hsize_t>(m.cycles) + 1)
    fail("/wavefronts: offsets do not match the cycles attribute");
  return static_cast<index_t>(ne[0]);
}

void field_checks::check_offset_ends(index_t first, index_t last, index_t logged) const {
  if (first != 0 || last != logged) fail("/wavefronts: offsets do not match the neuron count");
}

void field_checks::check_offsets(std::span<const index_t> v, index_t first_k,
                                 index_t logged) const {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] < 0 || v[k] > logged || (k > 0 && v[k] < v[k - 1]))
      fail("/wavefronts/offsets: not ascending within [0, M] at " +
           std::to_string(first_k + static_cast<index_t>(k)));
}

void field_checks::check_neurons(std::span<const index_t> v, index_t size) const {
  for (const index_t i : v)
    if (i < 0 || i >= size)
      fail("/wavefronts/neurons: index " + std::to_string(i) + " outside the field");
}

} // namespace wenn::h5

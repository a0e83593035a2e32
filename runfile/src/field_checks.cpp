#include "field_checks.hpp"

#include "wenn/engine/neighbourhood.hpp"

#include <algorithm>
#include <exception>

namespace wenn::h5 {

field_checks::field_checks(std::string file, const std::string& field, std::int64_t version)
    : file_(std::move(file)), where_("/fields/" + field), version_(version) {}

void field_checks::fail(const std::string& what) const {
  throw run_file_error(file_ + ": " + where_ + what);
}

field_meta field_checks::read_meta(hid_t group) const {
  const attributes a(group, file_ + ": " + where_);
  field_meta m = a.field();
  field_encoding& e = m.encoding;
  if (version_ >= 2) {
    const std::string w = a.text("weight_encoding");
    if (w == "dense")
      e.weights = weight_encoding::dense;
    else if (w != "adapted_slot")
      fail(": attribute 'weight_encoding' is '" + w + "', expected adapted_slot or dense");
  }
  const handle act = open_dataset(group, "activation");
  const handle wts = open_dataset(group, "weights");
  const auto at = stored_type(act.get()), wt = stored_type(wts.get());
  if (!at) fail("/activation: not a number type a run file holds");
  if (!wt) fail("/weights: not a number type a run file holds");
  e.activation = *at;
  e.weight = *wt;
  if (e.weights == weight_encoding::adapted_slot) {
    // int8 slots (-1 for none) up to version 2, unsigned connections since 3.
    const bool ok = version_ <= 2
                        ? e.weight == number_type::int8
                        : e.weight == number_type::uint8 || e.weight == number_type::uint16;
    if (!ok)
      fail(std::string("/weights: adapted slots stored as ") + to_string(e.weight) + ", expected " +
           (version_ <= 2 ? "int8" : "uint8 or uint16") + " in a version " +
           std::to_string(version_) + " file");
  } else {
    const auto x = extent(wts.get());
    if (x.empty() || x.back() < 1 || x.back() > 4096)
      fail("/weights: dense weights need a last axis of 1 to 4096 weights per neuron");
    e.connectivity = static_cast<int>(x.back());
  }
  return m;
}

void field_checks::check_encoding(const field_encoding& want, const field_encoding& got) const {
  // An adapted-slot field's connections are read in any width and version.
  if (want.weights != got.weights || want.activation != got.activation ||
      (want.weights == weight_encoding::dense && want.weight != got.weight) ||
      (want.connectivity != 0 && want.connectivity != got.connectivity))
    fail(" holds " + to_string(got) + ", expected " + to_string(want));
}

std::optional<number_type> field_checks::stored_type(hid_t ds) {
  handle t(H5Dget_type(ds), H5Tclose);
  if (!t) return std::nullopt;
  const std::size_t size = H5Tget_size(t.get());
  switch (H5Tget_class(t.get())) {
  case H5T_INTEGER:
    return number_type_for(false, H5Tget_sign(t.get()) == H5T_SGN_2, size);
  case H5T_FLOAT:
    return number_type_for(true, true, size);
  default:
    return std::nullopt;
  }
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
  // A filter this HDF5 cannot load (a plugin not installed) would fail the first read
  // with nothing but "cannot be read"; name it instead.
  const handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
  const int filters = dcpl ? H5Pget_nfilters(dcpl.get()) : 0;
  for (int k = 0; k < filters; ++k) {
    unsigned flags = 0, config = 0;
    std::size_t values = 0;
    const H5Z_filter_t id = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(k), &flags, &values,
                                           nullptr, 0, nullptr, &config);
    if (id >= 0 && H5Zfilter_avail(id) <= 0)
      fail("/" + path + " is compressed with " + filter_name(id) +
           ", which this HDF5 cannot load (install Debian's hdf5-filter-plugin, or set "
           "HDF5_PLUGIN_PATH to the folder that holds the plugin)");
  }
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

void field_checks::check_weights_shape(hid_t ds, const field_meta& m) const {
  std::vector<hsize_t> want(m.dims.begin(), m.dims.end());
  if (m.encoding.weights == weight_encoding::dense)
    want.push_back(static_cast<hsize_t>(m.encoding.connectivity));
  if (extent(ds) != want)
    fail(m.encoding.weights == weight_encoding::dense
             ? "/weights: shape is not the dims attribute and the weights per neuron"
             : "/weights: shape does not match the dims attribute");
}

index_t field_checks::check_log_extents(hid_t neurons, hid_t offsets, const field_meta& m) const {
  const auto ne = extent(neurons);
  const auto oe = extent(offsets);
  if (ne.size() != 1 || oe.size() != 1 || m.cycles < 0 ||
      oe[0] != static_cast<hsize_t>(m.cycles) + 1)
    fail("/wavefronts: offsets do not match the cycles attribute");
  // Read as int64 whatever they are stored as (uint32 since version 2): integers only.
  for (const hid_t ds : {neurons, offsets}) {
    const auto t = stored_type(ds);
    if (!t || *t == number_type::float32 || *t == number_type::float64)
      fail("/wavefronts: indices are not integers");
  }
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

int field_checks::connectivity_of(const field_meta& m) const {
  if (m.periodic.size() != m.dims.size()) fail(": attribute 'periodic' does not match 'dims'");
  if (m.neighbourhood_order < 1) fail(": attribute 'neighbourhood_order' is out of range");
  try {
    return wenn::connectivity_of(m);
  } catch (const std::exception& e) {
    fail(std::string(": attributes 'dims' and 'neighbourhood_order': ") + e.what());
  }
}

void field_checks::to_connections(number_type stored, const void* in, std::size_t count,
                                  std::uint16_t* out, int connectivity) const {
  auto bad = [&](long long v, std::size_t q) {
    fail("/weights: " + std::string(version_ <= 2 ? "slot " : "connection ") + std::to_string(v) +
         " at neuron " + std::to_string(q) + ", expected " +
         (version_ <= 2 ? "-1 to " + std::to_string(connectivity - 1)
                        : "0 to " + std::to_string(connectivity)));
  };
  const auto n = static_cast<long long>(connectivity);
  // Stored values v become v + shift, which must lie in [0, n].
  auto convert = [&](const auto* v, long long shift) {
    for (std::size_t q = 0; q < count; ++q) {
      const long long k = static_cast<long long>(v[q]) + shift;
      if (k < 0 || k > n) bad(v[q], q);
      out[q] = static_cast<std::uint16_t>(k);
    }
  };
  if (stored == number_type::int8)
    convert(static_cast<const std::int8_t*>(in), 1);
  else if (stored == number_type::uint8)
    convert(static_cast<const std::uint8_t*>(in), 0);
  else if (stored == number_type::uint16)
    convert(static_cast<const std::uint16_t*>(in), 0);
  else
    fail(std::string("/weights: adapted slots stored as ") + to_string(stored));
}

} // namespace wenn::h5

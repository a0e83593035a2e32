#include "wenn/engine/replay.hpp"

#include "wenn/engine/errors.hpp"

#include "field_checks.hpp"
#include "hdf5_detail.hpp"

#include <hdf5.h>

#include <algorithm>
#include <optional>

namespace wenn {
namespace {

using h5::handle;
using h5::native;

} // namespace

struct field_log_reader::impl {
  std::string file_name, name;
  std::optional<h5::field_checks> check; // names file and field in every failure
  handle file, group, neurons, offsets;
  field_meta meta;
  index_t size = 0;
  index_t logged = 0;

  [[noreturn]] void fail(const std::string& what) const { check->fail(what); }

  handle open_dataset(const std::string& path) const {
    return check->open_dataset(group.get(), path);
  }

  // [begin, end) of a 1-D int64 dataset, one hyperslab.
  std::vector<index_t> slice(const handle& ds, index_t begin, index_t end, const char* what) const {
    std::vector<index_t> v(static_cast<std::size_t>(end - begin));
    if (v.empty()) return v;
    handle fs(H5Dget_space(ds.get()), H5Sclose);
    const hsize_t off = static_cast<hsize_t>(begin), count = v.size();
    H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &off, nullptr, &count, nullptr);
    handle ms(H5Screate_simple(1, &count, nullptr), H5Sclose);
    if (H5Dread(ds.get(), H5T_NATIVE_INT64, ms.get(), fs.get(), H5P_DEFAULT, v.data()) < 0)
      fail(std::string("/wavefronts/") + what + " cannot be read (truncated file?)");
    return v;
  }

  template <class T>
  std::vector<T> whole(const char* what) const {
    handle ds = open_dataset(what);
    std::vector<T> v(static_cast<std::size_t>(size));
    if (H5Dread(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail(std::string("/") + what + " cannot be read (truncated file?)");
    return v;
  }

  template <class T>
  std::vector<T> at(const char* what, std::span<const index_t> neurons) const {
    std::vector<T> out(neurons.size());
    if (neurons.empty()) return out;
    for (const index_t i : neurons)
      if (i < 0 || i >= size) throw logic_error("field_log_reader: neuron outside the field");
    // Many points: one sequential read beats a point selection that revisits chunks.
    if (neurons.size() * 8 >= static_cast<std::size_t>(size)) {
      const std::vector<T> all = whole<T>(what);
      for (std::size_t q = 0; q < neurons.size(); ++q)
        out[q] = all[static_cast<std::size_t>(neurons[q])];
      return out;
    }
    // Few points: select them in ascending order (chunk by chunk), each once.
    std::vector<index_t> sorted(neurons.begin(), neurons.end());
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    const std::size_t rank = meta.dims.size();
    std::vector<hsize_t> coords(sorted.size() * rank);
    for (std::size_t q = 0; q < sorted.size(); ++q) {
      index_t i = sorted[q];
      for (std::size_t a = rank; a-- > 0;) {
        coords[q * rank + a] = static_cast<hsize_t>(i % meta.dims[a]);
        i /= meta.dims[a];
      }
    }
    handle ds = open_dataset(what);
    handle fs(H5Dget_space(ds.get()), H5Sclose);
    if (H5Sselect_elements(fs.get(), H5S_SELECT_SET, sorted.size(), coords.data()) < 0)
      fail(std::string("/") + what + ": cannot select neurons");
    const hsize_t count = sorted.size();
    handle ms(H5Screate_simple(1, &count, nullptr), H5Sclose);
    std::vector<T> got(sorted.size());
    if (H5Dread(ds.get(), native<T>(), ms.get(), fs.get(), H5P_DEFAULT, got.data()) < 0)
      fail(std::string("/") + what + " cannot be read (truncated file?)");
    for (std::size_t q = 0; q < neurons.size(); ++q) {
      const auto p = std::lower_bound(sorted.begin(), sorted.end(), neurons[q]) - sorted.begin();
      out[q] = got[static_cast<std::size_t>(p)];
    }
    return out;
  }
};

field_log_reader::field_log_reader(const std::filesystem::path& path, const std::string& field)
    : impl_(std::make_unique<impl>()) {
  auto& m = *impl_;
  m.file_name = path.string();
  m.name = field;
  m.check.emplace(m.file_name, field);
  {
    // The same checks and messages as every other reader: missing, not HDF5, not
    // ours, another format version. It also silences HDF5's own error printing.
    const run_file_reader check(path);
    const auto names = check.field_names();
    if (std::find(names.begin(), names.end(), field) == names.end())
      throw run_file_error(m.file_name + ": no field '" + field + "'");
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw run_file_error(m.file_name + ": cannot open as HDF5 (truncated?)");
  m.file = handle(f, H5Fclose);
  m.group = handle(H5Gopen2(f, m.check->where().c_str(), H5P_DEFAULT), H5Gclose);
  if (!m.group) m.fail(" cannot be opened");

  m.meta = m.check->read_meta(m.group.get());
  m.size = m.check->size_of(m.meta);
  // Shapes only: the arrays themselves are read when asked for.
  for (const char* a : {"occupancy", "activation", "weights"})
    m.check->check_shape(m.open_dataset(a).get(), m.meta, a);
  m.neurons = m.open_dataset("wavefronts/neurons");
  m.offsets = m.open_dataset("wavefronts/offsets");
  m.logged = m.check->check_log_extents(m.neurons.get(), m.offsets.get(), m.meta);
  const auto first = m.slice(m.offsets, 0, 1, "offsets");
  const auto last = m.slice(m.offsets, m.meta.cycles, m.meta.cycles + 1, "offsets");
  m.check->check_offset_ends(first[0], last[0], m.logged);
}

field_log_reader::~field_log_reader() = default;

const std::string& field_log_reader::field_name() const {
  return impl_->name;
}
const field_meta& field_log_reader::meta() const {
  return impl_->meta;
}
index_t field_log_reader::size() const {
  return impl_->size;
}
index_t field_log_reader::logged_neurons() const {
  return impl_->logged;
}

std::vector<index_t> field_log_reader::read_offsets(index_t first, index_t last) const {
  if (first < 0 || first > last || last > cycles())
    throw logic_error("field_log_reader: offsets outside the log");
  auto v = impl_->slice(impl_->offsets, first, last + 1, "offsets");
  impl_->check->check_offsets(v, first, impl_->logged);
  return v;
}

std::vector<index_t> field_log_reader::read_neurons(index_t begin, index_t end) const {
  if (begin < 0 || begin > end || end > impl_->logged)
    throw logic_error("field_log_reader: neurons outside the log");
  auto v = impl_->slice(impl_->neurons, begin, end, "neurons");
  impl_->check->check_neurons(v, impl_->size);
  return v;
}

std::vector<std::uint8_t> field_log_reader::read_occupancy() const {
  return impl_->whole<std::uint8_t>("occupancy");
}

std::vector<std::int32_t>
field_log_reader::read_activation_at(std::span<const index_t> neurons) const {
  return impl_->at<std::int32_t>("activation", neurons);
}

std::vector<std::int8_t> field_log_reader::read_weights_at(std::span<const index_t> neurons) const {
  return impl_->at<std::int8_t>("weights", neurons);
}

// --- replay ----------------------------------------------------------------------------

std::span<const index_t> replayed_state::wavefront(index_t k) const {
  if (k < 0 || k >= cycle) throw logic_error("replayed_state: wavefront outside the state");
  const auto b = static_cast<std::size_t>(offsets[static_cast<std::size_t>(k)]);
  const auto e = static_cast<std::size_t>(offsets[static_cast<std::size_t>(k) + 1]);
  return std::span<const index_t>(neurons).subspan(b, e - b);
}

std::vector<index_t> replayed_state::turned_active(index_t n) const {
  std::vector<index_t> out(static_cast<std::size_t>(n), -1);
  for (index_t k = 0; k < cycle; ++k)
    for (const index_t i : wavefront(k)) out[static_cast<std::size_t>(i)] = k;
  return out;
}

replayed_state replay(const field_log_reader& log, index_t cycle) {
  if (cycle < 0 || cycle > log.cycles()) {
    // Built with += : GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
    std::string msg = "cycle ";
    msg += std::to_string(cycle);
    msg += " is outside the run of field '";
    msg += log.field_name();
    msg += "': expected 0 <= K <= ";
    msg += std::to_string(log.cycles());
    throw input_error(msg);
  }
  replayed_state s;
  s.cycle = cycle;
  s.offsets = log.read_offsets(0, cycle);
  s.neurons = log.read_neurons(0, s.offsets.back());
  return s;
}

std::vector<std::int32_t> replayed_activation(const field_log_reader& log,
                                              const replayed_state& state) {
  std::vector<std::int32_t> out(static_cast<std::size_t>(log.size()), 0);
  const auto v = log.read_activation_at(state.neurons);
  for (std::size_t q = 0; q < v.size(); ++q) out[static_cast<std::size_t>(state.neurons[q])] = v[q];
  return out;
}

std::vector<std::int8_t> replayed_weights(const field_log_reader& log,
                                          const replayed_state& state) {
  std::vector<std::int8_t> out(static_cast<std::size_t>(log.size()), -1);
  const auto v = log.read_weights_at(state.neurons);
  for (std::size_t q = 0; q < v.size(); ++q) out[static_cast<std::size_t>(state.neurons[q])] = v[q];
  return out;
}

bounding_box bounds_of(const shape& s, std::span<const index_t> neurons) {
  bounding_box b;
  if (neurons.empty()) return b;
  const auto r = static_cast<std::size_t>(s.rank());
  std::vector<index_t> c(r);
  b.lo.assign(r, 0);
  b.hi.assign(r, 0);
  bool first = true;
  for (const index_t i : neurons) {
    s.coords(i, c);
    for (std::size_t a = 0; a < r; ++a) {
      b.lo[a] = first ? c[a] : std::min(b.lo[a], c[a]);
      b.hi[a] = first ? c[a] : std::max(b.hi[a], c[a]);
    }
    first = false;
  }
  return b;
}

} // namespace wenn

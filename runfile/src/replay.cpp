#include "wenn/runfile/replay.hpp"

#include "wenn/engine/errors.hpp"

#include "field_checks.hpp"
#include "hdf5_detail.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <string_view>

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

  // All of dataset `what` as values of type t into out (room for all of them).
  void whole(const char* what, number_type t, void* out) const {
    handle ds = open_dataset(what);
    if (H5Dread(ds.get(), h5::native(t), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
      fail(std::string("/") + what + " cannot be read (truncated file?)");
  }

  // The values of each given neuron in dataset `what`, as type t (which must be the
  // stored type), in the neurons' order: one, or with `dense` the `per` along the last
  // axis.
  void at(const char* what, number_type t, bool dense, std::size_t per,
          std::span<const index_t> neurons, const array_sink& sink) const {
    const std::size_t esz = h5::size_of(t);
    auto* out = static_cast<std::byte*>(sink(neurons.size() * per));
    handle ds = open_dataset(what);
    if (h5::field_checks::stored_type(ds.get()) != t)
      fail(std::string("/") + what + " is not stored as " + to_string(t));
    if (neurons.empty()) return;
    for (const index_t i : neurons)
      if (i < 0 || i >= size) throw logic_error("field_log_reader: neuron outside the field");
    const std::size_t row = per * esz; // one neuron's bytes
    // Many points: one sequential read beats a point selection that revisits chunks.
    if (neurons.size() * 8 >= static_cast<std::size_t>(size)) {
      std::vector<std::byte> all(static_cast<std::size_t>(size) * row);
      whole(what, t, all.data());
      for (std::size_t q = 0; q < neurons.size(); ++q)
        std::memcpy(out + q * row, all.data() + static_cast<std::size_t>(neurons[q]) * row, row);
      return;
    }
    // Few points: select them in ascending order (chunk by chunk), each once; dense
    // weights are `per` points a neuron, along the last axis.
    std::vector<index_t> sorted(neurons.begin(), neurons.end());
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    const std::size_t rank = meta.dims.size() + (dense ? 1 : 0);
    const std::size_t count = sorted.size() * per;
    std::vector<hsize_t> coords(count * rank);
    for (std::size_t q = 0; q < sorted.size(); ++q)
      for (std::size_t s = 0; s < per; ++s) {
        hsize_t* c = coords.data() + (q * per + s) * rank;
        index_t i = sorted[q];
        for (std::size_t a = meta.dims.size(); a-- > 0;) {
          c[a] = static_cast<hsize_t>(i % meta.dims[a]);
          i /= meta.dims[a];
        }
        if (dense) c[rank - 1] = s;
      }
    handle fs(H5Dget_space(ds.get()), H5Sclose);
    if (H5Sselect_elements(fs.get(), H5S_SELECT_SET, count, coords.data()) < 0)
      fail(std::string("/") + what + ": cannot select neurons");
    const hsize_t n = count;
    handle ms(H5Screate_simple(1, &n, nullptr), H5Sclose);
    std::vector<std::byte> got(count * esz);
    if (H5Dread(ds.get(), h5::native(t), ms.get(), fs.get(), H5P_DEFAULT, got.data()) < 0)
      fail(std::string("/") + what + " cannot be read (truncated file?)");
    for (std::size_t q = 0; q < neurons.size(); ++q) {
      const auto p = std::lower_bound(sorted.begin(), sorted.end(), neurons[q]) - sorted.begin();
      std::memcpy(out + q * row, got.data() + static_cast<std::size_t>(p) * row, row);
    }
  }

  bool encoding_is_dense() const { return meta.encoding.weights == weight_encoding::dense; }
};

field_log_reader::field_log_reader(const std::filesystem::path& path, const std::string& field)
    : impl_(std::make_unique<impl>()) {
  auto& m = *impl_;
  m.file_name = path.string();
  m.name = field;
  {
    // The same checks and messages as every other reader: missing, not HDF5, not
    // ours, another format version. It also silences HDF5's own error printing.
    const run_file_reader check(path);
    const auto names = check.field_names();
    if (std::find(names.begin(), names.end(), field) == names.end())
      throw run_file_error(m.file_name + ": no field '" + field + "'");
    m.check.emplace(m.file_name, field, check.format_version());
  }
  // Its metadata was checked by run_file_reader above (run_file_check.hpp).
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw run_file_error(m.file_name + ": cannot open as HDF5 (truncated?)");
  m.file = handle(f, H5Fclose);
  m.group = handle(H5Gopen2(f, m.check->where().c_str(), H5P_DEFAULT), H5Gclose);
  if (!m.group) m.fail(" cannot be opened");

  m.meta = m.check->read_meta(m.group.get());
  m.size = m.check->size_of(m.meta);
  // Shapes only: the arrays themselves are read when asked for.
  for (const char* a : {"occupancy", "activation"})
    m.check->check_shape(m.open_dataset(a).get(), m.meta, a);
  m.check->check_weights_shape(m.open_dataset("weights").get(), m.meta);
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
  std::vector<std::uint8_t> v(static_cast<std::size_t>(impl_->size));
  impl_->whole("occupancy", number_type::uint8, v.data());
  return v;
}

void field_log_reader::read_at(const char* what, number_type t, std::span<const index_t> neurons,
                               const array_sink& sink) const {
  const bool dense = std::string_view(what) == "weights" && impl_->encoding_is_dense();
  const std::size_t per = dense ? static_cast<std::size_t>(impl_->meta.encoding.connectivity) : 1;
  impl_->at(what, t, dense, per, neurons, sink);
}

std::vector<std::uint16_t>
field_log_reader::read_connections_at(std::span<const index_t> neurons) const {
  const number_type t = impl_->meta.encoding.weight;
  std::vector<std::byte> raw;
  const std::size_t width = h5::size_of(t);
  impl_->at("weights", t, false, 1, neurons, [&raw, width](std::size_t n) -> void* {
    raw.resize(n * width);
    return raw.data();
  });
  std::vector<std::uint16_t> out(neurons.size());
  impl_->check->to_connections(t, raw.data(), out.size(), out.data(),
                               impl_->check->connectivity_of(impl_->meta));
  return out;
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

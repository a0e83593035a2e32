// The run-file reader (run_file.hpp): whole arrays, checked as field_checks.hpp checks
// every reader's field.
#include "wenn/runfile/run_file.hpp"

#include "field_checks.hpp"
#include "hdf5_detail.hpp"
#include "run_file_check.hpp"

#include <hdf5.h>

#include <algorithm>
#include <system_error>

namespace wenn {

using h5::handle;
using h5::native;

// --- reader ----------------------------------------------------------------------------

struct run_file_reader::impl {
  std::string name;
  handle file;

  [[noreturn]] void fail(const std::string& what) const {
    throw run_file_error(name + ": " + what);
  }

  bool exists(hid_t obj, const std::string& path) const { return h5::exists(obj, path); }
  h5::attributes attrs(hid_t obj, const std::string& where) const {
    return {obj, name + ": " + where};
  }

  // All of dataset ds (what, below the field) as values of type t into the storage
  // `sink` gives, failing as `check` does.
  void read_whole(hid_t ds, number_type t, const array_sink& sink, const h5::field_checks& check,
                  const char* what) const {
    hsize_t total = 1;
    for (auto d : h5::field_checks::extent(ds)) total *= d;
    void* out = sink(total);
    if (total > 0 && H5Dread(ds, h5::native(t), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
      check.fail(std::string("/") + what + " cannot be read (truncated file?)");
  }

  // All of the dataset at path below parent (a path of a planning run).
  template <class T>
  std::vector<T> read_dataset(hid_t parent, const std::string& path) const {
    if (!exists(parent, path)) fail("/" + path + " is missing");
    handle ds(H5Dopen2(parent, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds) fail("/" + path + " cannot be opened");
    hsize_t total = 1;
    for (auto d : h5::field_checks::extent(ds.get())) total *= d;
    std::vector<T> v(total);
    if (total > 0 && H5Dread(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail("/" + path + " cannot be read (truncated file?)");
    return v;
  }
};

run_file_reader::run_file_reader(const std::filesystem::path& path)
    : impl_(std::make_unique<impl>()) {
  h5::quiet();
  impl_->name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) impl_->fail("no such run file");
  // Before libhdf5 decodes any of it: its 1.10 decoders trust the sizes a damaged file
  // states (run_file_check.hpp).
  h5::check_run_file(path, impl_->name);
  if (H5Fis_hdf5(path.c_str()) <= 0) impl_->fail("not an HDF5 file (or truncated)");
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) impl_->fail("cannot open as HDF5 (truncated?)");
  impl_->file = handle(f, H5Fclose);
  if (H5Aexists(f, "format_version") <= 0) impl_->fail("not a wenn run file (no format_version)");
  const auto v = format_version();
  if (v < run_file_oldest_version || v > run_file_format_version)
    impl_->fail("run file format version " + std::to_string(v) + ", this wenn reads versions " +
                std::to_string(run_file_oldest_version) + " to " +
                std::to_string(run_file_format_version));
}

run_file_reader::~run_file_reader() = default;

std::int64_t run_file_reader::format_version() const {
  return impl_->attrs(impl_->file.get(), "/").scalar<std::int64_t>("format_version");
}
std::string run_file_reader::wenn_version() const {
  return impl_->attrs(impl_->file.get(), "/").text("wenn_version");
}
std::string run_file_reader::command_line() const {
  return impl_->attrs(impl_->file.get(), "/").text("command_line");
}

std::optional<std::string> run_file_reader::scenario() const {
  const hid_t f = impl_->file.get();
  if (H5Lexists(f, "scenario", H5P_DEFAULT) <= 0) return std::nullopt;
  handle ds(H5Dopen2(f, "scenario", H5P_DEFAULT), H5Dclose);
  if (!ds) impl_->fail("/scenario cannot be opened");
  handle t(H5Dget_type(ds.get()), H5Tclose);
  handle sp(H5Dget_space(ds.get()), H5Sclose);
  if (!t || !sp) impl_->fail("/scenario cannot be read");
  bool variable = false;
  if (const char* why = h5::text_refusal(t.get(), sp.get(), h5::file_size_of(f), variable))
    impl_->fail(std::string("/scenario ") + why);
  if (variable) {
    if (auto s = h5::read_vlen_dataset(ds.get())) return s;
    impl_->fail("/scenario is a damaged variable-length string");
  }
  std::string s(H5Tget_size(t.get()), '\0');
  if (H5Dread(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0)
    impl_->fail("/scenario cannot be read");
  return s.substr(0, s.find('\0'));
}

std::vector<std::string> run_file_reader::field_names() const {
  std::vector<std::string> names;
  const hid_t f = impl_->file.get();
  if (H5Lexists(f, "fields", H5P_DEFAULT) <= 0) return names;
  handle g(H5Gopen2(f, "fields", H5P_DEFAULT), H5Gclose);
  H5G_info_t info;
  // A damaged file can fail here; found by fuzzing (a length of -1 became a string of
  // 2^64 - 1 characters).
  if (!g || H5Gget_info(g.get(), &info) < 0) impl_->fail("/fields cannot be read (damaged file?)");
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t n =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (n < 0) impl_->fail("/fields: a field's name cannot be read (damaged file?)");
    std::string s(static_cast<std::size_t>(n), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size() + 1,
                       H5P_DEFAULT);
    names.push_back(s);
  }
  return names;
}

field_data run_file_reader::read_field(const std::string& name) const {
  field_data d;
  read_into(name, field_encoding{}, d, sink_into(d.activation), sink_into(d.weights));
  return d;
}

void run_file_reader::read_into(const std::string& name, const field_encoding& want,
                                field_meta& meta, std::vector<std::uint8_t>& occupancy,
                                const array_sink& activation, const array_sink& weights,
                                std::vector<index_t>& neurons,
                                std::vector<index_t>& offsets) const {
  const h5::field_checks check(impl_->name, name, format_version());
  const hid_t f = impl_->file.get();
  if (!impl_->exists(f, "fields/" + name)) impl_->fail("no field '" + name + "'");
  handle g(H5Gopen2(f, ("fields/" + name).c_str(), H5P_DEFAULT), H5Gclose);
  if (!g) check.fail(" cannot be opened");
  const hid_t gg = g.get();
  meta = check.read_meta(gg);
  check.check_encoding(want, meta.encoding);
  const index_t n = check.size_of(meta);
  auto array = [&](const char* what, number_type t, const array_sink& sink) {
    const handle ds = check.open_dataset(gg, what);
    if (what == std::string("weights"))
      check.check_weights_shape(ds.get(), meta);
    else
      check.check_shape(ds.get(), meta, what);
    impl_->read_whole(ds.get(), t, sink, check, what);
  };
  array("occupancy", number_type::uint8, sink_into(occupancy));
  array("activation", meta.encoding.activation, activation);
  if (meta.encoding.weights == weight_encoding::dense) {
    array("weights", meta.encoding.weight, weights);
  } else {
    // As stored, then as connections into the caller's uint16 values.
    std::vector<std::byte> raw;
    const auto width = h5::size_of(meta.encoding.weight);
    array("weights", meta.encoding.weight, [&raw, width](std::size_t count) -> void* {
      raw.resize(count * width);
      return raw.data();
    });
    const std::size_t count = raw.size() / width;
    check.to_connections(meta.encoding.weight, raw.data(), count,
                         static_cast<std::uint16_t*>(weights(count)), check.connectivity_of(meta));
  }
  const handle nds = check.open_dataset(gg, "wavefronts/neurons");
  const handle ods = check.open_dataset(gg, "wavefronts/offsets");
  const index_t logged = check.check_log_extents(nds.get(), ods.get(), meta);
  impl_->read_whole(nds.get(), number_type::int64, sink_into(neurons), check, "wavefronts/neurons");
  impl_->read_whole(ods.get(), number_type::int64, sink_into(offsets), check, "wavefronts/offsets");
  check.check_offset_ends(offsets.front(), offsets.back(), logged);
  check.check_offsets(offsets, 0, logged);
  check.check_neurons(neurons, n);
}

std::optional<std::pair<std::vector<double>, std::vector<std::uint64_t>>>
run_file_reader::read_array(const std::string& path) const {
  if (!impl_->exists(impl_->file.get(), path)) return std::nullopt;
  handle ds(H5Dopen2(impl_->file.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds) impl_->fail("/" + path + " cannot be opened");
  std::vector<std::uint64_t> dims;
  for (auto d : h5::field_checks::extent(ds.get())) dims.push_back(d);
  return std::make_pair(impl_->read_dataset<double>(impl_->file.get(), path), dims);
}

} // namespace wenn

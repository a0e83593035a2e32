#include "wenn/engine/run_file.hpp"

#include "wenn/engine/errors.hpp"

#include "hdf5_detail.hpp"

#include <hdf5.h>

#include <cstdio>
#include <system_error>
#include <unistd.h>

#ifndef WENN_VERSION
#define WENN_VERSION "unknown"
#endif

namespace wenn {
namespace {

using h5::handle;
using h5::native;
using h5::string_type;

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what);
  return id;
}
void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("HDF5: " + what);
}

handle group(hid_t parent, const std::string& path) {
  handle lcpl(check(H5Pcreate(H5P_LINK_CREATE), "lcpl"), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return {check(H5Gcreate2(parent, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                "create group " + path),
          H5Gclose};
}

void attr_string(hid_t obj, const char* name, const std::string& value) {
  handle t = string_type();
  handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  handle a(check(H5Acreate2(obj, name, t.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  const char* p = value.c_str();
  check(H5Awrite(a.get(), t.get(), &p), name);
}

template <class T>
void attr_array(hid_t obj, const char* name, std::span<const T> v) {
  const hsize_t n = v.size();
  handle sp(H5Screate_simple(1, &n, nullptr), H5Sclose);
  handle a(check(H5Acreate2(obj, name, native<T>(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  check(H5Awrite(a.get(), native<T>(), v.data()), name);
}

template <class T>
void attr_scalar(hid_t obj, const char* name, T v) {
  handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  handle a(check(H5Acreate2(obj, name, native<T>(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  check(H5Awrite(a.get(), native<T>(), &v), name);
}

template <class T>
void dataset(hid_t parent, const char* name, std::span<const hsize_t> dims, std::span<const T> data,
             bool compress) {
  handle sp(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "space"),
            H5Sclose);
  handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  if (compress && total > 4096) {
    // Chunks of about 1 MiB along the leading axes; occupancy compresses well.
    std::vector<hsize_t> chunk(dims.begin(), dims.end());
    hsize_t sz = total * sizeof(T);
    for (std::size_t a = 0; a < chunk.size() && sz > (1u << 20); ++a) {
      while (chunk[a] > 1 && sz > (1u << 20)) {
        const hsize_t before = chunk[a];
        chunk[a] = (chunk[a] + 1) / 2;
        sz = sz / before * chunk[a];
      }
    }
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl.get(), 1);
  }
  handle ds(
      check(H5Dcreate2(parent, name, native<T>(), sp.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
            name),
      H5Dclose);
  if (total > 0)
    check(H5Dwrite(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), name);
}

// An extendible 1-D int64 dataset that wavefronts are appended to as they come.
class appender {
public:
  appender() = default;
  appender(hid_t parent, const char* name) {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1 << 16;
    handle sp(H5Screate_simple(1, &zero, &unlimited), H5Sclose);
    handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    ds_ = handle(check(H5Dcreate2(parent, name, H5T_NATIVE_INT64, sp.get(), H5P_DEFAULT, dcpl.get(),
                                  H5P_DEFAULT),
                       name),
                 H5Dclose);
  }
  // Buffered: small wavefronts are gathered into one write of at least a chunk.
  void append(std::span<const std::int64_t> v) {
    buf_.insert(buf_.end(), v.begin(), v.end());
    if (buf_.size() >= (1u << 16)) flush();
  }
  void flush() {
    if (buf_.empty()) return;
    const hsize_t add = buf_.size();
    const hsize_t total = size_ + add;
    check(H5Dset_extent(ds_.get(), &total), "extend");
    handle fs(H5Dget_space(ds_.get()), H5Sclose);
    const hsize_t off = size_;
    H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &off, nullptr, &add, nullptr);
    handle ms(H5Screate_simple(1, &add, nullptr), H5Sclose);
    check(H5Dwrite(ds_.get(), H5T_NATIVE_INT64, ms.get(), fs.get(), H5P_DEFAULT, buf_.data()),
          "append");
    size_ = total;
    buf_.clear();
  }
  void close() { ds_.reset(); }

private:
  handle ds_;
  std::vector<std::int64_t> buf_;
  hsize_t size_ = 0;
};

} // namespace

// --- writer ----------------------------------------------------------------------------

struct run_file_writer::field_writer::impl {
  handle grp;
  field_meta meta;
  appender neurons, offsets;
  std::int64_t written = 0;
  std::int64_t cycles = 0;
  bool finished = false;
};

run_file_writer::field_writer::field_writer(std::unique_ptr<impl> p) : impl_(std::move(p)) {}
run_file_writer::field_writer::~field_writer() = default;

void run_file_writer::field_writer::on_wavefront(std::span<const index_t> neurons) {
  impl_->neurons.append(neurons);
  impl_->written += static_cast<std::int64_t>(neurons.size());
  const std::int64_t off = impl_->written;
  impl_->offsets.append(std::span<const std::int64_t>(&off, 1));
  ++impl_->cycles;
}

void run_file_writer::field_writer::finish(std::span<const std::int32_t> activation,
                                           std::span<const std::int8_t> weights) {
  auto& m = *impl_;
  std::vector<hsize_t> dims(m.meta.dims.begin(), m.meta.dims.end());
  // Written raw: deflate on these two cost more than the whole event-stepper run at
  // 1.6e7 neurons (bench/SCALING.md); occupancy, mostly runs of 0 and 1, stays deflated.
  dataset<std::int32_t>(m.grp.get(), "activation", dims, activation, false);
  dataset<std::int8_t>(m.grp.get(), "weights", dims, weights, false);
  m.neurons.flush();
  m.offsets.flush();
  m.neurons.close();
  m.offsets.close();
  attr_scalar<std::int64_t>(m.grp.get(), "cycles", m.cycles);
  m.finished = true;
  m.grp.reset();
}

struct run_file_writer::impl {
  std::filesystem::path final_path, tmp_path;
  handle file;
  std::vector<std::unique_ptr<field_writer>> fields;
  bool committed = false;
};

run_file_writer::run_file_writer(const std::filesystem::path& path, const std::string& command_line)
    : impl_(std::make_unique<impl>()) {
  h5::quiet();
  impl_->final_path = path;
  const auto folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // Built with += : GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string tmp_name = ".";
  tmp_name += path.filename().string();
  tmp_name += '.';
  tmp_name += std::to_string(::getpid());
  tmp_name += ".tmp";
  impl_->tmp_path = folder / tmp_name;
  const hid_t f = H5Fcreate(impl_->tmp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0)
    throw input_error(path.string() + ": cannot create the run file in " + folder.string());
  impl_->file = handle(f, H5Fclose);
  attr_scalar<std::int64_t>(f, "format_version", run_file_format_version);
  attr_string(f, "wenn_version", WENN_VERSION);
  attr_string(f, "command_line", command_line);
  attr_string(f, "format", "wenn run file");
}

run_file_writer::~run_file_writer() {
  if (!impl_ || impl_->committed) return;
  impl_->fields.clear();
  impl_->file.reset();
  std::error_code ec;
  std::filesystem::remove(impl_->tmp_path, ec);
}

const std::filesystem::path& run_file_writer::temporary_path() const {
  return impl_->tmp_path;
}

void run_file_writer::write_scenario(const std::string& text) {
  handle t = string_type();
  handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  handle ds(check(H5Dcreate2(impl_->file.get(), "scenario", t.get(), sp.get(), H5P_DEFAULT,
                             H5P_DEFAULT, H5P_DEFAULT),
                  "scenario"),
            H5Dclose);
  const char* p = text.c_str();
  check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "scenario");
}

run_file_writer::field_writer&
run_file_writer::begin_field(const std::string& name, const field_meta& meta,
                             std::span<const std::uint8_t> occupancy) {
  auto p = std::make_unique<field_writer::impl>();
  p->meta = meta;
  p->grp = group(impl_->file.get(), "fields/" + name);
  const hid_t g = p->grp.get();
  attr_array<std::int64_t>(g, "dims", meta.dims);
  attr_array<std::uint8_t>(g, "periodic", meta.periodic);
  attr_string(g, "neighbourhood", meta.neighbourhood);
  attr_scalar<std::int64_t>(g, "neighbourhood_order", meta.neighbourhood_order);
  attr_string(g, "mode", meta.mode);
  attr_scalar<std::int64_t>(g, "threads", meta.threads);
  attr_array<std::int64_t>(g, "goal", meta.goal);
  if (meta.start) attr_array<std::int64_t>(g, "start", *meta.start);
  attr_string(g, "axes", meta.axes);
  attr_array<double>(g, "cell_size", meta.cell_size);
  attr_array<double>(g, "first_centre", meta.first_centre);
  if (meta.fixed_theta) attr_scalar<double>(g, "fixed_theta", *meta.fixed_theta);
  std::vector<hsize_t> dims(meta.dims.begin(), meta.dims.end());
  dataset<std::uint8_t>(g, "occupancy", dims, occupancy, true);
  handle wf = group(g, "wavefronts");
  p->neurons = appender(wf.get(), "neurons");
  p->offsets = appender(wf.get(), "offsets");
  const std::int64_t zero = 0;
  p->offsets.append(std::span<const std::int64_t>(&zero, 1));
  impl_->fields.push_back(std::unique_ptr<field_writer>(new field_writer(std::move(p))));
  return *impl_->fields.back();
}

void run_file_writer::write_path(const std::string& robot, const std::string& kind,
                                 std::span<const double> rows) {
  handle g = group(impl_->file.get(), "paths/" + robot);
  const hsize_t dims[2] = {rows.size() / 3, 3};
  dataset<double>(g.get(), kind.c_str(), dims, rows, false);
}

void run_file_writer::commit() {
  for (const auto& f : impl_->fields)
    if (!f->impl_->finished) throw logic_error("run file committed with an unfinished field");
  impl_->fields.clear();
  check(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), "flush");
  impl_->file.reset();
  std::error_code ec;
  std::filesystem::rename(impl_->tmp_path, impl_->final_path, ec);
  if (ec)
    throw input_error(impl_->final_path.string() + ": cannot write the run file (" + ec.message() +
                      ")");
  impl_->committed = true;
}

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

  template <class T>
  std::vector<T> read_dataset(hid_t parent, const std::string& path, const std::string& where,
                              std::vector<hsize_t>* dims_out = nullptr) const {
    if (!exists(parent, path)) fail(where + "/" + path + " is missing");
    handle ds(H5Dopen2(parent, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds) fail(where + "/" + path + " cannot be opened");
    handle sp(H5Dget_space(ds.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(sp.get());
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    H5Sget_simple_extent_dims(sp.get(), dims.data(), nullptr);
    hsize_t total = 1;
    for (auto d : dims) total *= d;
    std::vector<T> v(total);
    if (total > 0 && H5Dread(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail(where + "/" + path + " cannot be read (truncated file?)");
    if (dims_out) *dims_out = dims;
    return v;
  }
};

run_file_reader::run_file_reader(const std::filesystem::path& path)
    : impl_(std::make_unique<impl>()) {
  h5::quiet();
  impl_->name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) impl_->fail("no such run file");
  if (H5Fis_hdf5(path.c_str()) <= 0) impl_->fail("not an HDF5 file (or truncated)");
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) impl_->fail("cannot open as HDF5 (truncated?)");
  impl_->file = handle(f, H5Fclose);
  if (H5Aexists(f, "format_version") <= 0) impl_->fail("not a wenn run file (no format_version)");
  const auto v = format_version();
  if (v != run_file_format_version)
    impl_->fail("run file format version " + std::to_string(v) + ", this wenn reads version " +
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
  handle t = string_type();
  char* p = nullptr;
  if (H5Dread(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
    impl_->fail("/scenario cannot be read");
  std::string s = p ? p : "";
  H5free_memory(p);
  return s;
}

std::vector<std::string> run_file_reader::field_names() const {
  std::vector<std::string> names;
  const hid_t f = impl_->file.get();
  if (H5Lexists(f, "fields", H5P_DEFAULT) <= 0) return names;
  handle g(H5Gopen2(f, "fields", H5P_DEFAULT), H5Gclose);
  H5G_info_t info;
  H5Gget_info(g.get(), &info);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t n =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    std::string s(static_cast<std::size_t>(n), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size() + 1,
                       H5P_DEFAULT);
    names.push_back(s);
  }
  return names;
}

field_data run_file_reader::read_field(const std::string& name) const {
  const std::string where = "/fields/" + name;
  const hid_t f = impl_->file.get();
  if (!impl_->exists(f, "fields/" + name)) impl_->fail("no field '" + name + "'");
  handle g(H5Gopen2(f, ("fields/" + name).c_str(), H5P_DEFAULT), H5Gclose);
  const hid_t gg = g.get();
  field_data d;
  auto& m = d.meta;
  m = impl_->attrs(gg, where).field();

  std::int64_t n = 1;
  for (auto v : m.dims) n *= v;
  const std::vector<hsize_t> want(m.dims.begin(), m.dims.end());
  auto check_dims = [&](const std::vector<hsize_t>& got, const char* what) {
    if (got != want) impl_->fail(where + "/" + what + ": shape does not match the dims attribute");
  };
  std::vector<hsize_t> got;
  d.occupancy = impl_->read_dataset<std::uint8_t>(gg, "occupancy", where, &got);
  check_dims(got, "occupancy");
  d.activation = impl_->read_dataset<std::int32_t>(gg, "activation", where, &got);
  check_dims(got, "activation");
  d.weights = impl_->read_dataset<std::int8_t>(gg, "weights", where, &got);
  check_dims(got, "weights");
  d.wavefront_neurons = impl_->read_dataset<std::int64_t>(gg, "wavefronts/neurons", where);
  d.wavefront_offsets = impl_->read_dataset<std::int64_t>(gg, "wavefronts/offsets", where);
  const auto& off = d.wavefront_offsets;
  if (off.size() != static_cast<std::size_t>(m.cycles) + 1 || off.front() != 0 ||
      off.back() != static_cast<std::int64_t>(d.wavefront_neurons.size()))
    impl_->fail(where + "/wavefronts: offsets do not match the cycles attribute and neuron count");
  for (std::size_t k = 1; k < off.size(); ++k)
    if (off[k] < off[k - 1])
      impl_->fail(where + "/wavefronts/offsets: not ascending at " + std::to_string(k));
  for (auto i : d.wavefront_neurons)
    if (i < 0 || i >= n)
      impl_->fail(where + "/wavefronts/neurons: index " + std::to_string(i) + " outside the field");
  return d;
}

std::optional<std::vector<double>> run_file_reader::read_path(const std::string& robot,
                                                              const std::string& kind) const {
  const std::string p = "paths/" + robot + "/" + kind;
  if (!impl_->exists(impl_->file.get(), p)) return std::nullopt;
  return impl_->read_dataset<double>(impl_->file.get(), p, "");
}

} // namespace wenn

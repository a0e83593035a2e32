// The run-file writer (run_file.hpp): the caller's side copies into buffers for the
// writer thread (writer_thread.hpp), which makes every HDF5 call.
#include "run_file_writer_detail.hpp"

#include "wenn/engine/stop_point.hpp"

#include <hdf5.h>

#include <system_error>
#include <unistd.h>

#ifndef WENN_VERSION
#define WENN_VERSION "unknown"
#endif

namespace wenn {
namespace {

// When a write is refused at the last flush, H5Fclose fails and HDF5 1.10 keeps the freed
// file under a live id, which its exit handler then closes again and crashes. We close
// every file ourselves, so HDF5 need not clean up at exit; told before it initialises
// (static initialisation comes first), it installs no handler.
[[maybe_unused]] const bool no_hdf5_exit_handler = (H5dont_atexit(), true);

} // namespace

void writer_detail::root_attributes(hid_t f, const std::string& command_line) {
  attr_scalar<std::int64_t>(f, "format_version", run_file_format_version);
  attr_string(f, "wenn_version", WENN_VERSION);
  attr_string(f, "command_line", command_line);
  attr_string(f, "format", "wenn run file");
}

std::filesystem::path temporary_path_for(const std::filesystem::path& path, std::int64_t pid) {
  const auto folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string tmp_name = ".";
  tmp_name += path.filename().string();
  tmp_name += '.';
  tmp_name += std::to_string(pid);
  tmp_name += ".tmp";
  return folder / tmp_name;
}

bool compression_available(wavefront_compression c) {
  if (c == wavefront_compression::none) return true;
  h5::quiet();
  // Loads the plugin when HDF5 has not yet: a filter found here is one H5Dcreate can use.
  return H5Zfilter_avail(lz4_filter) > 0;
}

run_file_writer::run_file_writer(const std::filesystem::path& path, const std::string& command_line,
                                 run_file_options options)
    : impl_(std::make_unique<impl>()) {
  h5::quiet();
  if (!compression_available(options.compression))
    throw input_error(path.string() + ": cannot compress the wavefront log with " +
                      to_string(options.compression) + ": HDF5 cannot load its " +
                      filter_name(lz4_filter) +
                      " plugin (install Debian's hdf5-filter-plugin, or set HDF5_PLUGIN_PATH "
                      "to the folder that holds it)");
  impl_->options = options;
  impl_->final_path = path;
  const auto folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  impl_->tmp_path = temporary_path_for(path, ::getpid());
  const hid_t f = H5Fcreate(impl_->tmp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0)
    throw input_error(path.string() + ": cannot create the run file in " + folder.string());
  impl_->file = handle(f, H5Fclose);
  try {
    root_attributes(f, command_line);
    // From here on only the writer thread calls HDF5.
    impl_->worker.start();
  } catch (const system_failure& e) {
    impl_->remove_temporary();
    throw impl_->write_error(e);
  } catch (...) {
    impl_->remove_temporary();
    throw;
  }
  stop_point("run_file_created");
}

run_file_writer::~run_file_writer() {
  if (!impl_) return;
  impl_->worker.abandon();
  if (impl_->committed) return;
  // The writer thread is gone: its ids are closed here, then the file is removed.
  impl_->fields.clear();
  impl_->states.clear();
  impl_->remove_temporary();
}

const std::filesystem::path& run_file_writer::temporary_path() const {
  return impl_->tmp_path;
}

void run_file_writer::write_scenario(const std::string& text) {
  impl_->rethrow_if_failed();
  impl* w = impl_.get();
  w->worker.submit([w, text](std::byte*) {
    handle t = string_type(text.size() + 1);
    handle sp(H5Screate(H5S_SCALAR), H5Sclose);
    handle ds(check(H5Dcreate2(w->file.get(), "scenario", t.get(), sp.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT),
                    "scenario"),
              H5Dclose);
    check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), "scenario");
  });
}

run_file_writer::field_writer&
run_file_writer::begin_field(const std::string& name, const field_meta& meta,
                             std::span<const std::uint8_t> occupancy) {
  return begin(name, meta, occupancy, nullptr);
}

run_file_writer::field_writer&
run_file_writer::begin_field(const std::string& name, const field_meta& meta,
                             const field_writer::array_fill& occupancy) {
  return begin(name, meta, {}, &occupancy);
}

run_file_writer::field_writer& run_file_writer::begin(const std::string& name,
                                                      const field_meta& meta,
                                                      std::span<const std::uint8_t> occupancy,
                                                      const field_writer::array_fill* fill) {
  impl_->rethrow_if_failed();
  if (meta.dims.empty()) throw logic_error("run file field '" + name + "' without axes");
  for (const auto& s : impl_->states)
    if (s->name == name) throw std::runtime_error("HDF5: create group fields/" + name);
  const field_encoding& e = meta.encoding;
  if (e.weights == weight_encoding::dense
          ? e.connectivity < 1
          : e.connectivity != 0 ||
                (e.weight != number_type::uint8 && e.weight != number_type::uint16))
    throw logic_error("run file field '" + name + "': an encoding of " + to_string(e.weights) +
                      " weights with connectivity " + std::to_string(e.connectivity) + " and " +
                      to_string(e.weight) + " values");
  if (e.weights == weight_encoding::adapted_slot && e.weight == number_type::uint8) {
    if (meta.periodic.size() == meta.dims.size() && meta.neighbourhood_order >= 1 &&
        connection_bytes(connectivity_of(meta)) != 1)
      throw logic_error("run file field '" + name +
                        "': uint8 connections for a neighbourhood that needs uint16");
  }
  auto st = std::make_unique<field_state>();
  st->name = name;
  st->meta = meta;
  st->dims.assign(meta.dims.begin(), meta.dims.end());
  st->weight_dims = st->dims;
  if (e.weights == weight_encoding::dense) {
    st->per_neuron = static_cast<hsize_t>(e.connectivity);
    st->weight_dims.push_back(st->per_neuron);
  }
  st->n = product(st->dims);
  st->narrow = narrow_wavefront_indices(static_cast<std::int64_t>(st->n));
  st->compression = impl_->options.compression;
  if (st->narrow) st->neurons = stream_dataset(number_type::uint32);
  if (!fill && occupancy.size() != st->n)
    throw logic_error("run file field '" + name + "': occupancy of " +
                      std::to_string(occupancy.size()) + " values for " + std::to_string(st->n) +
                      " neurons");
  // A run touches each neuron at most once, so N + 1 entries hold a field's wavefronts
  // and offsets; a small field keeps to small buffers.
  const std::size_t cap =
      static_cast<std::size_t>(std::min<hsize_t>(buffer_entries, std::max<hsize_t>(st->n + 1, 16)));
  st->stream_chunk = cap;
  if (fill) {
    // Blocks of a multiple of 8 neurons, each packed where its bits go.
    constexpr hsize_t block = hsize_t{1} << 22;
    st->occupancy = byte_buffer(static_cast<std::size_t>((st->n + 7) / 8));
    st->occupancy_packed = true;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(std::min(block, st->n)));
    auto* bits = reinterpret_cast<std::uint8_t*>(st->occupancy.data());
    for (hsize_t first = 0; first < st->n; first += block) {
      const hsize_t n = std::min(block, st->n - first);
      (*fill)(static_cast<index_t>(first), static_cast<index_t>(n), bytes.data());
      if (!pack_bits(std::span(bytes.data(), static_cast<std::size_t>(n)), bits + first / 8))
        throw logic_error("run file field '" + name +
                          "': an occupancy fill of values other "
                          "than 0 and 1");
    }
  } else if (!(st->occupancy_packed = pack_bits(occupancy, st->occupancy))) {
    st->occupancy = byte_buffer(occupancy.size());
    if (!occupancy.empty()) std::memcpy(st->occupancy.data(), occupancy.data(), occupancy.size());
  }

  impl* w = impl_.get();
  field_state* f = st.get();
  std::size_t warm = 0;
  if (cap == buffer_entries) {
    // The buffers in circulation hold at most about a quarter of a byte a neuron (two at
    // least, so that the run fills one while the writer thread writes the other): a
    // field's own state is 7 to 8 bytes a neuron, and eight 4 MiB buffers would be 3 more
    // at 1e7 neurons (bench/README.md, "Bytes per neuron"). They are faulted in at
    // finish(), not here: a run of uint32 wavefronts fills none of them, and held
    // through the run they would add to its peak.
    warm = std::clamp<std::size_t>(st->n / (4 * buffer_bytes), 2, pool_target);
    w->worker.set_pool_target(warm);
  }
  impl_->states.push_back(std::move(st));
  w->worker.submit([w, f](std::byte*) { w->create_field(*f); });

  auto p = std::make_unique<field_writer::impl>();
  p->owner = w;
  p->worker = &w->worker;
  p->st = f;
  p->cap = cap;
  p->narrow = f->narrow;
  p->warm = warm;
  const std::int64_t zero = 0;
  p->push(p->offsets, false, &zero, 1);
  impl_->fields.push_back(std::unique_ptr<field_writer>(new field_writer(std::move(p))));
  stop_point("field_begun");
  return *impl_->fields.back();
}

void run_file_writer::write_array(const std::string& path, std::span<const double> values,
                                  std::vector<std::uint64_t> dims,
                                  std::vector<std::pair<std::string, std::string>> text_attributes,
                                  std::vector<std::pair<std::string, double>> number_attributes) {
  impl_->rethrow_if_failed();
  std::uint64_t total = 1;
  for (auto d : dims) total *= d;
  if (dims.empty() || total != values.size())
    throw logic_error("array values do not fill the extents given");
  impl* w = impl_.get();
  w->worker.submit([w, path, v = std::vector<double>(values.begin(), values.end()),
                    hd = std::vector<hsize_t>(dims.begin(), dims.end()),
                    texts = std::move(text_attributes),
                    numbers = std::move(number_attributes)](std::byte*) {
    // "a/b/c": the groups a/b as needed, then the dataset c in them.
    const auto slash = path.rfind('/');
    handle g;
    if (slash != std::string::npos) g = open_or_create_group(w->file.get(), path.substr(0, slash));
    const std::string leaf = slash == std::string::npos ? path : path.substr(slash + 1);
    handle d = dataset<double>(g ? g.get() : w->file.get(), leaf.c_str(), hd, v.data());
    for (const auto& [name, value] : texts) attr_string(d.get(), name.c_str(), value);
    for (const auto& [name, value] : numbers) attr_scalar(d.get(), name.c_str(), value);
  });
}

void run_file_writer::commit() {
  if (!impl_->worker.running()) throw logic_error("run file writer already closed");
  for (const auto& f : impl_->fields)
    if (!f->impl_->finished) throw logic_error("run file committed with an unfinished field");
  impl_->rethrow_if_failed();
  impl* w = impl_.get();
  w->worker.finish_and_join([w] {
    w->states.clear();
    w->zeros = {};
    check(H5Fclose(w->file.release()), "close");
  });
  impl_->rethrow_if_failed();
  impl_->fields.clear();
  stop_point("run_file_closed"); // complete, under its temporary name
  std::error_code ec;
  std::filesystem::rename(impl_->tmp_path, impl_->final_path, ec);
  if (ec)
    throw input_error(impl_->final_path.string() + ": cannot write the run file (" + ec.message() +
                      ")");
  impl_->committed = true;
  stop_point("run_file_committed");
}

} // namespace wenn

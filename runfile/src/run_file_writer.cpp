// The run-file writer (run_file.hpp): the caller's side copies into buffers for the
// writer thread (writer_thread.hpp), which makes every HDF5 call.
#include "wenn/runfile/run_file.hpp"

#include "wenn/engine/buffer.hpp"
#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/stop_point.hpp"

#include "bit_pack.hpp"
#include "h5_write.hpp"
#include "hdf5_detail.hpp"
#include "hyperslab.hpp"
#include "writer_thread.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <system_error>
#include <utility>

#include <unistd.h>

#ifndef WENN_VERSION
#define WENN_VERSION "unknown"
#endif

namespace wenn {
namespace {

using namespace h5;
using detail::buffer_bytes;
using detail::buffer_entries;
using detail::pack_bits;
using detail::unpack_bits;
using detail::writer_thread;

// When a write is refused at the last flush, H5Fclose fails and HDF5 1.10 keeps the freed
// file under a live id, which its exit handler then closes again and crashes. We close
// every file ourselves, so HDF5 need not clean up at exit; told before it initialises
// (static initialisation comes first), it installs no handler.
[[maybe_unused]] const bool no_hdf5_exit_handler = (H5dont_atexit(), true);

// Full-size buffers the writer thread faults in ahead of a large field.
constexpr std::size_t pool_target = writer_thread::limits{}.pool_target;

// --- the writer thread's side of a field -------------------------------------------------

// /fields/<name>/wavefronts/{neurons,offsets}: 1-D, of `type`, appended batch by batch.
// Made at the first batch: a stream that ends within it gets an exact contiguous dataset
// (a small run makes a small file), a longer one an extendible one whose chunks are one
// batch each. Compressed, every stream is chunked (filters need chunks); a batch is one
// whole chunk, so each append is compressed and written on its own, as the run goes.
class stream_dataset {
public:
  // The type as a number_type: the H5T_NATIVE_* ids are HDF5 calls, made on the writer
  // thread only.
  explicit stream_dataset(number_type type) : type_(type) {}
  void append(hid_t parent, const char* name, const void* v, hsize_t n, hsize_t chunk, bool last,
              wavefront_compression c) {
    const bool exact = last && c == wavefront_compression::none;
    if (!ds_) create(parent, name, exact ? n : 0, exact ? 0 : chunk, c);
    if (n == 0) return;
    const hsize_t total = size_ + n;
    if (chunked_) check(H5Dset_extent(ds_.get(), &total), "extend");
    handle fs(check(H5Dget_space(ds_.get()), "space"), H5Sclose);
    check(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &size_, nullptr, &n, nullptr), "select");
    handle ms(check(H5Screate_simple(1, &n, nullptr), "space"), H5Sclose);
    check(H5Dwrite(ds_.get(), native(type_), ms.get(), fs.get(), H5P_DEFAULT, v), "append");
    size_ = total;
  }
  void close() { close_checked(ds_, "wavefronts"); }

private:
  void create(hid_t parent, const char* name, hsize_t exact, hsize_t chunk,
              wavefront_compression c) {
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    // Every element is written exactly once: no fill values ahead of the data.
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
    handle sp;
    if (chunk > 0) {
      sp = handle(check(H5Screate_simple(1, &zero, &unlimited), "space"), H5Sclose);
      check(H5Pset_chunk(dcpl.get(), 1, &chunk), "chunk");
      if (c == wavefront_compression::lz4) {
        // Indices ascend within a wavefront: after the byte shuffle their high bytes are
        // long runs, which is what LZ4 finds.
        check(H5Pset_shuffle(dcpl.get()), "shuffle");
        check(H5Pset_filter(dcpl.get(), lz4_filter, H5Z_FLAG_MANDATORY, 0, nullptr), "lz4");
      }
      chunked_ = true;
    } else {
      sp = handle(check(H5Screate_simple(1, &exact, nullptr), "space"), H5Sclose);
    }
    ds_ = handle(check(H5Dcreate2(parent, name, native(type_), sp.get(), H5P_DEFAULT, dcpl.get(),
                                  H5P_DEFAULT),
                       name),
                 H5Dclose);
  }

  number_type type_;
  handle ds_;
  hsize_t size_ = 0;
  bool chunked_ = false;
};

// Wavefront indices as uint32 when every index fits: half the bytes of the log, which
// is most of a large file (docs/RUN_FILE.md); int64 otherwise.
bool narrow_indices(hsize_t neurons) {
  return neurons <= hsize_t{1} << 32;
}

struct field_state {
  std::string name;
  field_meta meta;
  std::vector<hsize_t> dims;        // the field's
  std::vector<hsize_t> weight_dims; // dims, and the connectivity for dense weights
  hsize_t n = 0;                    // neurons
  hsize_t per_neuron = 1;           // weights per neuron in the file
  hsize_t stream_chunk = 1;         // entries per wavefront batch
  byte_buffer occupancy;            // the caller's copy, until written
  bool occupancy_packed = false;    // as pack_bits packed it
  bool narrow = false;              // wavefront indices as uint32
  wavefront_compression compression = wavefront_compression::none;
  handle grp, wavefronts, activation, weights;
  stream_dataset neurons{number_type::int64}, offsets{number_type::int64};
  std::vector<std::uint32_t> narrowed; // the writer thread's: in-place batches as uint32
  bool prefilling = false;             // zeros are being written ahead of finish()
};

// The occupancy bytes [first, first + n), unpacked into `scratch` if need be.
const std::uint8_t* occupancy_bytes(const field_state& st, hsize_t first, hsize_t n,
                                    std::vector<std::uint8_t>& scratch) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(st.occupancy.data());
  if (!st.occupancy_packed) return p + first;
  scratch.resize(n);
  unpack_bits(p, first, n, scratch.data());
  return scratch.data();
}

// Writes the occupancy a block at a time (a chunk's worth, where it is compressed) as
// idle work, so that wavefront batches never wait long behind it. compressed_chunk()
// splits one axis at most, leading axes in chunks of 1 and trailing ones whole: every
// chunk is a run of consecutive elements.
struct occupancy_steps {
  field_state* st;
  handle ds;
  std::vector<hsize_t> chunk, at; // at: the next chunk, in chunk-grid coordinates
  std::vector<std::uint8_t> scratch;

  bool operator()() {
    const auto& dims = st->dims;
    const std::size_t r = dims.size();
    block b;
    b.start.resize(r);
    b.count.resize(r);
    b.n = 1;
    for (std::size_t a = 0; a < r; ++a) {
      b.start[a] = at[a] * chunk[a];
      b.count[a] = std::min(chunk[a], dims[a] - b.start[a]);
      b.first = b.first * dims[a] + b.start[a];
      b.n *= b.count[a];
    }
    write_block(ds.get(), H5T_NATIVE_UINT8, b, occupancy_bytes(*st, b.first, b.n, scratch),
                "occupancy");
    for (std::size_t a = r; a-- > 0;) { // next chunk, C order
      if (++at[a] * chunk[a] < dims[a]) return true;
      at[a] = 0;
    }
    close_checked(ds, "occupancy");
    st->occupancy.reset();
    return false;
  }
};

// Writes zeros over activation and then weights, a buffer at a time, so that the file's
// pages exist in the page cache before finish() overwrites them: allocating them is most
// of the cost of a first write, and this way it falls on the writer thread during the run.
struct prefill_steps {
  field_state* st;
  const std::byte* zeros; // buffer_bytes of them
  bool weights = false;
  hsize_t pos = 0;

  bool operator()() {
    if (!st->prefilling) return false;
    const number_type t = weights ? st->meta.encoding.weight : st->meta.encoding.activation;
    const block b = block_at(weights ? st->weight_dims : st->dims, buffer_bytes / size_of(t), pos);
    write_block(weights ? st->weights.get() : st->activation.get(), native(t), b, zeros, "prefill");
    pos += b.n;
    if (pos < st->n * (weights ? st->per_neuron : 1)) return true;
    if (weights) return st->prefilling = false;
    weights = true;
    pos = 0;
    return true;
  }
};

// Caller side of one wavefront dataset: entries gather in a buffer that goes to the
// writer thread when full.
struct stream_buffer {
  byte_buffer buf;
  std::size_t size = 0; // entries
  template <class T>
  T* data() {
    return reinterpret_cast<T*>(buf.data());
  }
};

} // namespace

// --- writer ----------------------------------------------------------------------------

struct run_file_writer::impl {
  std::filesystem::path final_path, tmp_path;
  handle file; // the writer thread's while it runs, as is all below but `fields`
  std::vector<std::unique_ptr<field_state>> states;
  byte_buffer zeros;
  std::vector<std::unique_ptr<field_writer>> fields;
  run_file_options options;
  bool committed = false;
  // Last: destroyed (joined) first, before the ids it may still use.
  writer_thread worker;

  const std::byte* zero_buffer() {
    static_assert(buffer_bytes >= mapped_from, "mapped, hence zero from the start");
    // Only ever read: its pages stay the kernel's zero page, not 4 MiB of the run's
    // memory.
    if (!zeros) zeros = byte_buffer(buffer_bytes);
    return zeros.data();
  }
  void create_field(field_state& st);

  // What the writer thread threw, on the caller; a refused system call (a full disk, a
  // file size limit) becomes the user's run_file_write_error, naming the file.
  run_file_write_error write_error(const system_failure& e) const {
    return run_file_write_error("cannot write " + final_path.string() + ": " +
                                std::system_category().message(e.error_number()));
  }
  void rethrow_if_failed() const {
    try {
      worker.rethrow_if_failed();
    } catch (const system_failure& e) {
      throw write_error(e);
    }
  }
  void remove_temporary() {
    file.reset();
    std::error_code ec;
    std::filesystem::remove(tmp_path, ec);
  }
};

struct run_file_writer::field_writer::impl {
  const run_file_writer::impl* owner = nullptr;
  writer_thread* worker = nullptr;
  field_state* st = nullptr;
  std::size_t cap = 1; // entries per stream buffer
  stream_buffer neurons, offsets;
  bool narrow = false; // neurons as uint32
  std::int64_t written = 0;
  std::int64_t cycles = 0;
  bool finished = false;
  // In-place wavefronts (on_wavefront_in_place) not yet handed over: one stretch of the
  // caller's memory.
  const std::int64_t* kept = nullptr;
  std::size_t kept_size = 0;

  // The first n kept entries to the writer thread, which narrows them itself when the
  // file stores uint32: the caller's thread only notes where they are.
  void hand_over_kept(std::size_t n, bool last) {
    const std::int64_t* p = kept;
    kept += n;
    kept_size -= n;
    field_state* f = st;
    worker->submit([f, p, n, last](std::byte*) {
      const void* v = p;
      if (f->narrow) {
        f->narrowed.resize(std::max(f->narrowed.size(), n));
        for (std::size_t q = 0; q < n; ++q) f->narrowed[q] = static_cast<std::uint32_t>(p[q]);
        v = f->narrowed.data();
      }
      f->neurons.append(f->wavefronts.get(), "neurons", v, n, f->stream_chunk, last,
                        f->compression);
    });
  }

  void hand_over(stream_buffer& s, bool is_neurons, bool last) {
    const hsize_t n = s.size;
    s.size = 0;
    field_state* f = st;
    worker->submit(
        [f, is_neurons, n, last](std::byte* p) {
          (is_neurons ? f->neurons : f->offsets)
              .append(f->wavefronts.get(), is_neurons ? "neurons" : "offsets", p, n,
                      f->stream_chunk, last, f->compression);
        },
        std::move(s.buf));
  }

  void push(stream_buffer& s, bool is_neurons, const std::int64_t* v, std::size_t n) {
    const bool to32 = is_neurons && narrow;
    while (n > 0) {
      if (!s.buf) s.buf = worker->acquire(cap * (to32 ? 4 : 8));
      const std::size_t k = std::min(n, cap - s.size);
      if (to32) {
        std::uint32_t* out = s.data<std::uint32_t>() + s.size;
        for (std::size_t q = 0; q < k; ++q) out[q] = static_cast<std::uint32_t>(v[q]);
      } else {
        std::memcpy(s.data<std::int64_t>() + s.size, v, k * sizeof(std::int64_t));
      }
      s.size += k;
      v += k;
      n -= k;
      if (s.size == cap) hand_over(s, is_neurons, false);
    }
  }

  // fill(first, n, out) writes the values of neurons [first, first + n) (per of them a
  // neuron, of type t) to out, block by block into buffers for the writer thread to
  // write into dataset `which`, of shape `dims`. Blocks hold whole neurons: block_at
  // keeps trailing axes whole, and a buffer holds far more than one neuron's values.
  void write_array(const array_fill& fill, number_type t, const std::vector<hsize_t>& dims,
                   hsize_t per, handle field_state::*which, const char* what) {
    const std::size_t esz = size_of(t);
    const hsize_t total = st->n * per;
    const std::size_t bytes = std::min<std::size_t>(buffer_bytes, total * esz);
    field_state* f = st;
    for (hsize_t pos = 0; pos < total;) {
      block b = block_at(dims, buffer_bytes / esz, pos);
      byte_buffer buf = worker->acquire(bytes);
      fill(static_cast<index_t>(b.first / per), static_cast<index_t>(b.n / per), buf.data());
      pos += b.n;
      worker->submit([f, which, what, t, b = std::move(b)](
                         std::byte* p) { write_block((f->*which).get(), native(t), b, p, what); },
                     std::move(buf));
    }
  }
};

void run_file_writer::impl::create_field(field_state& st) {
  st.grp = group(file.get(), "fields/" + st.name);
  const hid_t g = st.grp.get();
  const field_meta& meta = st.meta;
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
  attr_string(g, "weight_encoding", to_string(meta.encoding.weights));

  // Written raw, contiguous: deflating these two costs more than a whole event run on a
  // large field (bench/README.md). Every element is written (by finish()).
  {
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
    st.activation =
        create_dataset(g, "activation", native(meta.encoding.activation), st.dims, dcpl.get());
    st.weights =
        create_dataset(g, "weights", native(meta.encoding.weight), st.weight_dims, dcpl.get());
  }

  if (st.n > compress_above) {
    // Written in blocks as idle work, raw (contiguous) unless the wavefronts are
    // compressed: deflate, even at level 1, took about 0.3 s of a core for a 4096^2 map,
    // the core a 2-thread run's stepper wanted (bench/README.md).
    const auto chunk = compressed_chunk(st.dims, 1);
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    if (st.compression == wavefront_compression::lz4) {
      check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk");
      check(H5Pset_filter(dcpl.get(), lz4_filter, H5Z_FLAG_MANDATORY, 0, nullptr), "lz4");
    } else {
      H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER); // every element is written
    }
    handle ds = create_dataset(g, "occupancy", H5T_NATIVE_UINT8, st.dims, dcpl.get());
    // Held by a shared_ptr: std::function wants a copyable target, handles are not.
    auto steps = std::make_shared<occupancy_steps>(
        occupancy_steps{&st, std::move(ds), chunk, std::vector<hsize_t>(st.dims.size(), 0), {}});
    worker.add_idle([steps] { return (*steps)(); });
  } else {
    std::vector<std::uint8_t> scratch;
    dataset<std::uint8_t>(g, "occupancy", st.dims, occupancy_bytes(st, 0, st.n, scratch));
    st.occupancy.reset();
  }
  st.wavefronts = group(g, "wavefronts");

  if (st.n * sizeof(std::int32_t) >= buffer_bytes) {
    st.prefilling = true;
    worker.add_idle(prefill_steps{&st, zero_buffer()});
  }
}

run_file_writer::field_writer::field_writer(std::unique_ptr<impl> p) : impl_(std::move(p)) {}
run_file_writer::field_writer::~field_writer() = default;

void run_file_writer::field_writer::on_wavefront(std::span<const index_t> neurons) {
  auto& m = *impl_;
  m.owner->rethrow_if_failed();
  if (m.finished) throw logic_error("wavefront for a finished run file field");
  if (m.kept_size > 0) m.hand_over_kept(m.kept_size, false); // in order
  m.push(m.neurons, true, neurons.data(), neurons.size());
  m.written += static_cast<std::int64_t>(neurons.size());
  m.push(m.offsets, false, &m.written, 1);
  ++m.cycles;
}

void run_file_writer::field_writer::on_wavefront_in_place(std::span<const index_t> neurons) {
  auto& m = *impl_;
  m.owner->rethrow_if_failed();
  if (m.finished) throw logic_error("wavefront for a finished run file field");
  if (!neurons.empty()) {
    if (m.neurons.size > 0) m.hand_over(m.neurons, true, false); // in order
    if (m.kept_size > 0 && m.kept + m.kept_size != neurons.data())
      m.hand_over_kept(m.kept_size, false);
    if (m.kept_size == 0) m.kept = neurons.data();
    m.kept_size += neurons.size();
    // Batches of cap entries, as the copying path hands them over.
    while (m.kept_size >= m.cap) m.hand_over_kept(m.cap, false);
  }
  m.written += static_cast<std::int64_t>(neurons.size());
  m.push(m.offsets, false, &m.written, 1);
  ++m.cycles;
}

const field_encoding& run_file_writer::field_writer::encoding() const {
  return impl_->st->meta.encoding;
}

void run_file_writer::field_writer::finish(std::span<const std::int32_t> activation,
                                           std::span<const std::uint16_t> connections) {
  const field_state& st = *impl_->st;
  const field_encoding& e = st.meta.encoding;
  if (e.weights != weight_encoding::adapted_slot || e.activation != number_type::int32 ||
      (e.weight != number_type::uint8 && e.weight != number_type::uint16))
    throw logic_error("run file field '" + st.name +
                      "': int32 activations and connections for a field of another encoding");
  for (const auto& [size, what] :
       {std::pair{activation.size(), "an activation"}, std::pair{connections.size(), "a weights"}})
    if (size != st.n)
      throw logic_error("run file field '" + st.name + "': " + what + " array of " +
                        std::to_string(size) + " values for " + std::to_string(st.n) + " neurons");
  const bool narrow = e.weight == number_type::uint8;
  if (narrow)
    for (const auto k : connections)
      if (k > 255)
        throw logic_error("run file field '" + st.name + "': connection " + std::to_string(k) +
                          " does not fit its uint8 connections");
  finish(
      [activation](index_t first, index_t n, void* out) {
        std::memcpy(out, activation.data() + first,
                    static_cast<std::size_t>(n) * sizeof(std::int32_t));
      },
      [connections, narrow](index_t first, index_t n, void* out) {
        if (!narrow) {
          std::memcpy(out, connections.data() + first,
                      static_cast<std::size_t>(n) * sizeof(std::uint16_t));
          return;
        }
        auto* o = static_cast<std::uint8_t*>(out);
        for (index_t q = 0; q < n; ++q)
          o[q] = static_cast<std::uint8_t>(connections[static_cast<std::size_t>(first + q)]);
      });
}

void run_file_writer::field_writer::finish(const array_fill& activation,
                                           const array_fill& weights) {
  auto& m = *impl_;
  m.owner->rethrow_if_failed();
  if (m.finished) throw logic_error("run file field finished twice");
  field_state* f = m.st;
  // Ahead of the data in the queue: no zeros may land after it.
  m.worker->submit([f](std::byte*) { f->prefilling = false; });
  // At most one of the two holds entries; the other's empty batch appends nothing.
  if (m.kept_size > 0) m.hand_over_kept(m.kept_size, true);
  m.hand_over(m.neurons, true, true);
  m.hand_over(m.offsets, false, true);
  m.write_array(activation, f->meta.encoding.activation, f->dims, 1, &field_state::activation,
                "activation");
  m.write_array(weights, f->meta.encoding.weight, f->weight_dims, f->per_neuron,
                &field_state::weights, "weights");
  const std::int64_t cycles = m.cycles;
  m.worker->submit([f, cycles](std::byte*) {
    close_checked(f->activation, "activation");
    close_checked(f->weights, "weights");
    f->neurons.close();
    f->offsets.close();
    attr_scalar<std::int64_t>(f->grp.get(), "cycles", cycles);
    f->wavefronts.reset();
    f->grp.reset();
  });
  m.finished = true;
  stop_point("field_finished");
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
  try {
    attr_scalar<std::int64_t>(f, "format_version", run_file_format_version);
    attr_string(f, "wenn_version", WENN_VERSION);
    attr_string(f, "command_line", command_line);
    attr_string(f, "format", "wenn run file");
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
  st->narrow = narrow_indices(st->n);
  st->compression = impl_->options.compression;
  if (st->narrow) st->neurons = stream_dataset(number_type::uint32);
  if (occupancy.size() != st->n)
    throw logic_error("run file field '" + name + "': occupancy of " +
                      std::to_string(occupancy.size()) + " values for " + std::to_string(st->n) +
                      " neurons");
  // A run touches each neuron at most once, so N + 1 entries hold a field's wavefronts
  // and offsets; a small field keeps to small buffers.
  const std::size_t cap =
      static_cast<std::size_t>(std::min<hsize_t>(buffer_entries, std::max<hsize_t>(st->n + 1, 16)));
  st->stream_chunk = cap;
  st->occupancy_packed = pack_bits(occupancy, st->occupancy);
  if (!st->occupancy_packed) {
    st->occupancy = byte_buffer(occupancy.size());
    if (!occupancy.empty()) std::memcpy(st->occupancy.data(), occupancy.data(), occupancy.size());
  }

  impl* w = impl_.get();
  field_state* f = st.get();
  if (cap == buffer_entries) {
    // The buffers in circulation hold at most about a quarter of a byte a neuron (two at
    // least, so that the run fills one while the writer thread writes the other): a
    // field's own state is 7 to 8 bytes a neuron, and eight 4 MiB buffers were 3 more
    // at 1e7 neurons (bench/README.md, "Bytes per neuron").
    const std::size_t k = std::clamp<std::size_t>(st->n / (4 * buffer_bytes), 2, pool_target);
    w->worker.set_pool_target(k);
    w->worker.submit([w, k](std::byte*) { w->worker.warm(k); });
  }
  impl_->states.push_back(std::move(st));
  w->worker.submit([w, f](std::byte*) { w->create_field(*f); });

  auto p = std::make_unique<field_writer::impl>();
  p->owner = w;
  p->worker = &w->worker;
  p->st = f;
  p->cap = cap;
  p->narrow = f->narrow;
  const std::int64_t zero = 0;
  p->push(p->offsets, false, &zero, 1);
  impl_->fields.push_back(std::unique_ptr<field_writer>(new field_writer(std::move(p))));
  stop_point("field_begun");
  return *impl_->fields.back();
}

void run_file_writer::write_path(const std::string& robot, const std::string& kind,
                                 std::span<const double> xyz_rows,
                                 std::vector<std::pair<std::string, std::string>> text_attributes,
                                 std::size_t columns) {
  impl_->rethrow_if_failed();
  if (columns == 0 || xyz_rows.size() % columns != 0)
    throw logic_error("path rows do not fill whole rows of the columns given");
  impl* w = impl_.get();
  w->worker.submit([w, robot, kind, rows = std::vector<double>(xyz_rows.begin(), xyz_rows.end()),
                    attrs = std::move(text_attributes), columns](std::byte*) {
    handle g = open_or_create_group(w->file.get(), "paths/" + robot);
    const hsize_t dims[2] = {rows.size() / columns, columns};
    handle d = dataset<double>(g.get(), kind.c_str(), dims, rows.data());
    for (const auto& [name, value] : attrs) attr_string(d.get(), name.c_str(), value);
  });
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
    handle d = dataset<double>(w->file.get(), path.c_str(), hd, v.data());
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
    w->zeros.reset();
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

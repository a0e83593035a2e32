#pragma once
// Private to runfile/src: what the two halves of the run-file writer share, the field's
// state on the writer thread and the writer's and field writer's own. run_file_writer.cpp
// holds the writer (the file, its root, /scenario, arrays, commit), field_writer.cpp a
// field (its group and attributes, the wavefront batches, the final arrays).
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
#include <type_traits>
#include <utility>

namespace wenn {
namespace writer_detail {

using namespace h5;
using detail::buffer_bytes;
using detail::buffer_entries;
using detail::pack_bits;
using detail::unpack_bits;
using detail::writer_thread;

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

// A field group's attributes from its meta (cycles aside, written when the run ends),
// and the file's root attributes: the one writer of both, for the writer thread and the
// parallel writer.
void field_attributes(hid_t g, const field_meta& meta);
void root_attributes(hid_t f, const std::string& command_line);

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
inline const std::uint8_t* occupancy_bytes(const field_state& st, hsize_t first, hsize_t n,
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

// The zeros prefill_steps writes from, at a time. Small: a page that is only read still
// counts in the peak RSS here (a fresh mapping's reads fault in pages of its own, huge
// ones on huge-page memory: bench/README.md, "Bytes per neuron").
constexpr std::size_t prefill_bytes = std::size_t{256} << 10;

// Writes zeros over activation and then weights, a block at a time, so that the file's
// pages exist in the page cache before finish() overwrites them: allocating them is most
// of the cost of a first write, and this way it falls on the writer thread during the run.
struct prefill_steps {
  field_state* st;
  const std::byte* zeros; // prefill_bytes of them
  bool weights = false;
  hsize_t pos = 0;

  bool operator()() {
    if (!st->prefilling) return false;
    const number_type t = weights ? st->meta.encoding.weight : st->meta.encoding.activation;
    const block b = block_at(weights ? st->weight_dims : st->dims, prefill_bytes / size_of(t), pos);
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

} // namespace writer_detail

using namespace writer_detail;

// --- writer ----------------------------------------------------------------------------

struct run_file_writer::impl {
  std::filesystem::path final_path, tmp_path;
  handle file; // the writer thread's while it runs, as is all below but `fields`
  std::vector<std::unique_ptr<field_state>> states;
  std::vector<std::byte> zeros;
  std::vector<std::unique_ptr<field_writer>> fields;
  run_file_options options;
  bool committed = false;
  // Last: destroyed (joined) first, before the ids it may still use.
  writer_thread worker;

  const std::byte* zero_buffer() {
    if (zeros.empty()) zeros.assign(prefill_bytes, std::byte{0});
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
  bool narrow = false;  // neurons as uint32
  std::size_t warm = 0; // full-size buffers the writer thread faults in at finish()
  std::int64_t written = 0;
  std::int64_t cycles = 0;
  bool finished = false;
  // In-place wavefronts (on_wavefront_in_place) not yet handed over: one stretch of the
  // caller's memory.
  const std::int64_t* kept = nullptr;
  const std::uint32_t* kept32 = nullptr; // or these, from a log that keeps uint32
  std::size_t kept_size = 0;

  // The first n kept entries to the writer thread, which narrows them itself when the
  // file stores uint32: the caller's thread only notes where they are.
  void hand_over_kept(std::size_t n, bool last) {
    field_state* f = st;
    if (kept32) {
      // Stored as the file stores them: written where they are.
      const std::uint32_t* p = kept32;
      kept32 += n;
      kept_size -= n;
      worker->submit([f, p, n, last](std::byte*) {
        f->neurons.append(f->wavefronts.get(), "neurons", p, n, f->stream_chunk, last,
                          f->compression);
      });
      return;
    }
    const std::int64_t* p = kept;
    kept += n;
    kept_size -= n;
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

  // on_wavefront_in_place with entries of type T (int64, or uint32 as the file stores
  // them): noted where they are, handed over in batches of cap entries as the copying
  // path hands them over, so the file is the same.
  template <class T>
  void keep_in_place(std::span<const T> neurons) {
    owner->rethrow_if_failed();
    if (finished) throw logic_error("wavefront for a finished run file field");
    const T*& mine = [this]() -> const T*& {
      if constexpr (std::is_same_v<T, std::uint32_t>)
        return kept32;
      else
        return kept;
    }();
    if ((std::is_same_v<T, std::uint32_t> ? static_cast<const void*>(kept)
                                          : static_cast<const void*>(kept32)) != nullptr)
      throw logic_error("uint32 and int64 wavefronts in place for one field");
    if (!neurons.empty()) {
      if (this->neurons.size > 0) hand_over(this->neurons, true, false); // in order
      if (kept_size > 0 && mine + kept_size != neurons.data()) hand_over_kept(kept_size, false);
      if (kept_size == 0) mine = neurons.data();
      kept_size += neurons.size();
      while (kept_size >= cap) hand_over_kept(cap, false);
    }
    written += static_cast<std::int64_t>(neurons.size());
    push(offsets, false, &written, 1);
    ++cycles;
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
    const std::size_t esz = to32 ? 4 : 8;
    while (n > 0) {
      // The offsets, one a wavefront, fill a batch of cap entries only on the longest
      // runs: their buffer grows as they come (a full one from the start would be 4 MiB
      // of the run's peak). The batches, hence the file, stay the same.
      if (!s.buf)
        s.buf = is_neurons ? worker->acquire(cap * esz)
                           : byte_buffer(std::min<std::size_t>(cap, 1024) * esz);
      if (s.size == s.buf.size() / esz) {
        byte_buffer wider(std::min(cap, 2 * s.size) * esz);
        std::memcpy(wider.data(), s.buf.data(), s.size * esz);
        s.buf = std::move(wider);
      }
      const std::size_t k = std::min(n, s.buf.size() / esz - s.size);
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

} // namespace wenn

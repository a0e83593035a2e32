#include "wenn/engine/run_file.hpp"

#include "wenn/engine/buffer.hpp"
#include "wenn/engine/errors.hpp"

#include "hdf5_detail.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <utility>

#include <sys/mman.h>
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

handle open_or_create_group(hid_t parent, const std::string& path) {
  if (h5::exists(parent, path))
    return {check(H5Gopen2(parent, path.c_str(), H5P_DEFAULT), "open group " + path), H5Gclose};
  return group(parent, path);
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

hsize_t product(std::span<const hsize_t> dims) {
  hsize_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

// Chunks of about 1 MiB along the leading axes; occupancy, mostly runs of 0 and 1,
// compresses well.
std::vector<hsize_t> compressed_chunk(std::span<const hsize_t> dims, std::size_t elem_size) {
  std::vector<hsize_t> chunk(dims.begin(), dims.end());
  hsize_t sz = product(dims) * elem_size;
  for (std::size_t a = 0; a < chunk.size() && sz > (1u << 20); ++a) {
    while (chunk[a] > 1 && sz > (1u << 20)) {
      const hsize_t before = chunk[a];
      chunk[a] = (chunk[a] + 1) / 2;
      sz = sz / before * chunk[a];
    }
  }
  return chunk;
}

// Compression pays only above this many elements; smaller arrays are stored contiguous.
constexpr hsize_t compress_above = 4096;

handle create_dataset(hid_t parent, const char* name, hid_t type, std::span<const hsize_t> dims,
                      hid_t dcpl) {
  handle sp(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "space"),
            H5Sclose);
  return {check(H5Dcreate2(parent, name, type, sp.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT), name),
          H5Dclose};
}

// A small array written whole, contiguous (large ones go block by block, the occupancy
// compressed: see create_field).
template <class T>
handle dataset(hid_t parent, const char* name, std::span<const hsize_t> dims, const T* data) {
  handle ds = create_dataset(parent, name, native<T>(), dims, H5P_DEFAULT);
  if (product(dims) > 0)
    check(H5Dwrite(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  return ds;
}

// Closes a dataset and reports a failure: closing is where HDF5 flushes what it cached
// (the last compressed chunk), so a full disk may show only here.
void close_checked(handle& h, const char* what) {
  if (h) check(H5Dclose(h.release()), what);
}

// --- buffers -----------------------------------------------------------------------------

// What the caller's thread hands the writer thread at a time: one stream chunk of 2^19
// int64 wavefront entries, or one block of an equilibrium array.
constexpr std::size_t buffer_bytes = std::size_t{4} << 20;
constexpr std::size_t buffer_entries = buffer_bytes / sizeof(std::int64_t);
// At most this much waits for the writer thread; past it the producer waits, so that a
// run whose wavefronts come faster than the disk takes them cannot use unbounded memory.
constexpr std::size_t queue_limit_bytes = std::size_t{64} << 20;
constexpr std::size_t pool_max = queue_limit_bytes / buffer_bytes;
// Full-size buffers in circulation before the caller waits for one to come back rather
// than fault in a new one; the writer thread faults them in ahead of a large field.
constexpr std::size_t pool_target = 8;

// --- occupancy, one bit a neuron ------------------------------------------------------

// Occupancy comes one byte a neuron, almost always 0 or 1. Packed to a bit each (least
// significant first), the caller's copy touches an eighth of the fresh memory, which is
// most of what the copy costs. Returns false, leaving `out` alone, if a byte is not 0/1.
bool pack_bits(std::span<const std::uint8_t> v, byte_buffer& out) {
  const std::size_t n = v.size(), words = n / 8;
  byte_buffer b((n + 7) / 8);
  auto* o = reinterpret_cast<std::uint8_t*>(b.data());
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < words; ++i) {
    std::uint64_t x;
    std::memcpy(&x, v.data() + 8 * i, 8);
    seen |= x;
    // Byte k of x (0 or 1) lands on bit 56 + k; no two partial products share a bit.
    o[i] = static_cast<std::uint8_t>((x * 0x0102040810204080ULL) >> 56);
  }
  if (n % 8) {
    std::uint8_t last = 0;
    for (std::size_t k = 8 * words; k < n; ++k) {
      seen |= v[k];
      last = static_cast<std::uint8_t>(last | (v[k] & 1u) << (k - 8 * words));
    }
    o[words] = last;
  }
  if (seen & 0xFEFEFEFEFEFEFEFEULL) return false;
  out = std::move(b);
  return true;
}

// Bytes [first, first + n) of what pack_bits packed.
void unpack_bits(const std::uint8_t* bits, hsize_t first, hsize_t n, std::uint8_t* out) {
  static const auto spread = [] {
    std::array<std::uint64_t, 256> t{};
    for (unsigned v = 0; v < 256; ++v)
      for (unsigned k = 0; k < 8; ++k) t[v] |= std::uint64_t{(v >> k) & 1u} << (8 * k);
    return t;
  }();
  hsize_t i = first;
  const hsize_t end = first + n;
  auto one = [&] { *out++ = static_cast<std::uint8_t>((bits[i / 8] >> (i % 8)) & 1u); };
  for (; i < end && i % 8; ++i) one();
  for (; i + 8 <= end; i += 8, out += 8) std::memcpy(out, &spread[bits[i / 8]], 8);
  for (; i < end; ++i) one();
}

// --- blocks of an array ------------------------------------------------------------------

// A piece of a C-order array that is both one hyperslab and one run of elements
// [first, first + n): leading indices fixed, a range along one axis, trailing axes whole.
struct block {
  std::vector<hsize_t> start, count;
  hsize_t first = 0, n = 0;
};

// The block of at most `limit` (>= 1) elements that starts at element `pos`, blocks being
// taken in order from element 0.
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

// --- the writer thread -------------------------------------------------------------------

// The one thread that makes every HDF5 call of a writer while it runs. The caller's
// side copies what it is given and queues it, so a run is held up neither by compression
// nor by the disk, and HDF5 is never entered from two threads at once.
class writer_thread {
public:
  using task = std::function<void(std::byte*)>;

  writer_thread() = default;
  writer_thread(const writer_thread&) = delete;
  writer_thread& operator=(const writer_thread&) = delete;
  ~writer_thread() { abandon(); }

  void start() {
    thread_ = std::thread([this] { loop(); });
  }

  // --- the caller's thread

  /// Queues t, to be run with buf's bytes; waits while too much is queued already.
  void submit(task t, byte_buffer buf = {}) {
    const std::size_t bytes = buf.size();
    enqueue({std::move(t), std::move(buf), bytes, false});
  }

  /// A buffer of `bytes`. Full-size ones are recycled: while pool_target of them are
  /// out and some are queued, waiting for one to come back (the writer thread takes
  /// ~1 ms per buffer) costs less than faulting in fresh memory.
  byte_buffer acquire(std::size_t bytes) {
    if (bytes != buffer_bytes) return byte_buffer(bytes);
    {
      std::unique_lock lk(m_);
      space_cv_.wait(lk,
                     [&] { return !free_.empty() || pooled_ < pool_target || queued_bytes_ == 0; });
      if (!free_.empty()) {
        byte_buffer b = std::move(free_.back());
        free_.pop_back();
        return b;
      }
      ++pooled_;
    }
    return byte_buffer(bytes);
  }

  bool running() const { return thread_.joinable(); }

  /// Runs everything queued, then the idle work, then `closing`; joins.
  void finish_and_join(std::function<void()> closing) {
    enqueue({[this, closing = std::move(closing)](std::byte*) {
               stop_ = true;
               if (failed()) return;
               while (!idle_.empty())
                 if (!idle_.front()()) idle_.pop_front();
               closing();
             },
             {},
             0,
             true});
    thread_.join();
  }

  /// Drops whatever is queued and joins. Never throws.
  void abandon() noexcept {
    if (thread_.joinable()) {
      {
        std::lock_guard lk(m_);
        abandon_ = true;
      }
      work_cv_.notify_one();
      thread_.join();
    }
    // The thread is gone: what it held (HDF5 ids among them) goes with the caller.
    idle_.clear();
    queue_.clear();
    free_.clear();
  }

  bool failed() const { return failed_.load(std::memory_order_acquire); }

  void rethrow_if_failed() const {
    if (!failed()) return;
    std::exception_ptr e;
    {
      std::lock_guard lk(m_);
      e = error_;
    }
    std::rethrow_exception(e);
  }

  // --- the writer thread

  /// Work for when the queue is empty, one step per call; false when done.
  void add_idle(std::function<bool()> step) { idle_.push_back(std::move(step)); }

  /// Faults in full-size buffers for the pool, up to k in circulation.
  void warm(std::size_t k) {
    while (true) {
      {
        std::lock_guard lk(m_);
        if (pooled_ >= k) return;
        ++pooled_;
      }
      byte_buffer b(buffer_bytes);
      b.fault_in();
      {
        std::lock_guard lk(m_);
        free_.push_back(std::move(b));
      }
      space_cv_.notify_all();
    }
  }

private:
  struct job {
    task run;
    byte_buffer buf;
    std::size_t bytes = 0;
    bool closing = false; // runs even after a failure
  };

  void enqueue(job j) {
    {
      std::unique_lock lk(m_);
      space_cv_.wait(
          lk, [&] { return queued_bytes_ == 0 || queued_bytes_ + j.bytes <= queue_limit_bytes; });
      queued_bytes_ += j.bytes;
      queue_.push_back(std::move(j));
    }
    work_cv_.notify_one();
  }

  void loop() {
    h5::quiet(); // HDF5's automatic error printing is set per thread
    while (!stop_) {
      job j;
      bool have = false;
      {
        std::unique_lock lk(m_);
        if (idle_.empty()) work_cv_.wait(lk, [&] { return abandon_ || !queue_.empty(); });
        if (abandon_) return;
        if (!queue_.empty()) {
          j = std::move(queue_.front());
          queue_.pop_front();
          have = true;
        }
      }
      if (have) {
        // After a failure only the closing task runs (it checks for itself).
        guarded([&] {
          if (!failed() || j.closing) j.run(j.buf.data());
        });
        recycle(j);
      } else {
        guarded([&] {
          if (!idle_.front()()) idle_.pop_front();
        });
      }
    }
  }

  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (...) {
      // Kept for the caller's next call; the rest of the file is not worth writing.
      {
        std::lock_guard lk(m_);
        if (!error_) error_ = std::current_exception();
      }
      failed_.store(true, std::memory_order_release);
      idle_.clear();
    }
  }

  void recycle(job& j) {
    byte_buffer drop;
    {
      std::lock_guard lk(m_);
      queued_bytes_ -= j.bytes;
      if (j.buf.size() == buffer_bytes) {
        if (free_.size() < pool_max)
          free_.push_back(std::move(j.buf));
        else {
          drop = std::move(j.buf);
          --pooled_;
        }
      }
    }
    // Both a producer waiting for room and one waiting for a buffer may be waiting.
    space_cv_.notify_all();
  }

  mutable std::mutex m_;
  std::condition_variable work_cv_, space_cv_;
  std::deque<job> queue_;         // m_
  std::size_t queued_bytes_ = 0;  // m_
  std::vector<byte_buffer> free_; // m_
  std::size_t pooled_ = 0;        // m_: full-size buffers in existence
  bool abandon_ = false;          // m_
  std::exception_ptr error_;      // m_
  std::atomic<bool> failed_{false};
  std::deque<std::function<bool()>> idle_; // the writer thread's
  bool stop_ = false;                      // the writer thread's
  std::thread thread_;
};

// --- the writer thread's side of a field -------------------------------------------------

// /fields/<name>/wavefronts/{neurons,offsets}: int64, 1-D, appended batch by batch. Made
// at the first batch: a stream that ends within it gets an exact contiguous dataset (a
// small run makes a small file), a longer one an extendible one whose chunks are one
// batch each.
class stream_dataset {
public:
  void append(hid_t parent, const char* name, const std::int64_t* v, hsize_t n, hsize_t chunk,
              bool last) {
    if (!ds_) create(parent, name, last ? n : 0, last ? 0 : chunk);
    if (n == 0) return;
    const hsize_t total = size_ + n;
    if (chunked_) check(H5Dset_extent(ds_.get(), &total), "extend");
    handle fs(check(H5Dget_space(ds_.get()), "space"), H5Sclose);
    check(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &size_, nullptr, &n, nullptr), "select");
    handle ms(check(H5Screate_simple(1, &n, nullptr), "space"), H5Sclose);
    check(H5Dwrite(ds_.get(), H5T_NATIVE_INT64, ms.get(), fs.get(), H5P_DEFAULT, v), "append");
    size_ = total;
  }
  void close() { close_checked(ds_, "wavefronts"); }

private:
  void create(hid_t parent, const char* name, hsize_t exact, hsize_t chunk) {
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    // Every element is written exactly once: no fill values ahead of the data.
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
    handle sp;
    if (chunk > 0) {
      sp = handle(check(H5Screate_simple(1, &zero, &unlimited), "space"), H5Sclose);
      check(H5Pset_chunk(dcpl.get(), 1, &chunk), "chunk");
      chunked_ = true;
    } else {
      sp = handle(check(H5Screate_simple(1, &exact, nullptr), "space"), H5Sclose);
    }
    ds_ = handle(check(H5Dcreate2(parent, name, H5T_NATIVE_INT64, sp.get(), H5P_DEFAULT, dcpl.get(),
                                  H5P_DEFAULT),
                       name),
                 H5Dclose);
  }

  handle ds_;
  hsize_t size_ = 0;
  bool chunked_ = false;
};

struct field_state {
  std::string name;
  field_meta meta;
  std::vector<hsize_t> dims;
  hsize_t n = 0;                 // neurons
  hsize_t stream_chunk = 1;      // entries per wavefront batch
  byte_buffer occupancy;         // the caller's copy, until written
  bool occupancy_packed = false; // as pack_bits packed it
  handle grp, wavefronts, activation, weights;
  stream_dataset neurons, offsets;
  bool prefilling = false; // zeros are being written ahead of finish()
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

// Writes the occupancy chunk by chunk as idle work, so that wavefront batches never wait
// long behind its compression. compressed_chunk() splits one axis at most, leading axes
// in chunks of 1 and trailing ones whole: every chunk is a run of consecutive elements.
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
    const std::size_t esz = weights ? 1 : 4;
    const block b = block_at(st->dims, buffer_bytes / esz, pos);
    write_block(weights ? st->weights.get() : st->activation.get(),
                weights ? H5T_NATIVE_INT8 : H5T_NATIVE_INT32, b, zeros, "prefill");
    pos += b.n;
    if (pos < st->n) return true;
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
  std::int64_t* data() { return reinterpret_cast<std::int64_t*>(buf.data()); }
};

} // namespace

// --- writer ----------------------------------------------------------------------------

struct run_file_writer::impl {
  std::filesystem::path final_path, tmp_path;
  handle file; // the writer thread's while it runs, as is all below but `fields`
  std::vector<std::unique_ptr<field_state>> states;
  byte_buffer zeros;
  std::vector<std::unique_ptr<field_writer>> fields;
  bool committed = false;
  // Last: destroyed (joined) first, before the ids it may still use.
  writer_thread worker;

  const std::byte* zero_buffer() {
    static_assert(buffer_bytes >= mapped_from, "mapped, hence zero from the start");
    if (!zeros) {
      zeros = byte_buffer(buffer_bytes);
      zeros.fault_in();
    }
    return zeros.data();
  }
  void create_field(field_state& st);
};

struct run_file_writer::field_writer::impl {
  writer_thread* worker = nullptr;
  field_state* st = nullptr;
  std::size_t cap = 1; // entries per stream buffer
  stream_buffer neurons, offsets;
  std::int64_t written = 0;
  std::int64_t cycles = 0;
  bool finished = false;

  void hand_over(stream_buffer& s, bool is_neurons, bool last) {
    const hsize_t n = s.size;
    s.size = 0;
    field_state* f = st;
    worker->submit(
        [f, is_neurons, n, last](std::byte* p) {
          (is_neurons ? f->neurons : f->offsets)
              .append(f->wavefronts.get(), is_neurons ? "neurons" : "offsets",
                      reinterpret_cast<const std::int64_t*>(p), n, f->stream_chunk, last);
        },
        std::move(s.buf));
  }

  void push(stream_buffer& s, bool is_neurons, const std::int64_t* v, std::size_t n) {
    while (n > 0) {
      if (!s.buf) s.buf = worker->acquire(cap * sizeof(std::int64_t));
      const std::size_t k = std::min(n, cap - s.size);
      std::memcpy(s.data() + s.size, v, k * sizeof(std::int64_t));
      s.size += k;
      v += k;
      n -= k;
      if (s.size == cap) hand_over(s, is_neurons, false);
    }
  }

  // fill(first, n, out) writes elements [first, first + n) of an array of the field's
  // size to out, block by block into buffers for the writer thread to write into
  // dataset `which` of the field.
  template <class T, class Fill>
  void write_array(Fill&& fill, handle field_state::*which, const char* what) {
    const hsize_t limit = buffer_bytes / sizeof(T);
    const std::size_t bytes = std::min<std::size_t>(buffer_bytes, st->n * sizeof(T));
    field_state* f = st;
    for (hsize_t pos = 0; pos < f->n;) {
      block b = block_at(f->dims, limit, pos);
      byte_buffer buf = worker->acquire(bytes);
      fill(static_cast<index_t>(b.first), static_cast<index_t>(b.n),
           reinterpret_cast<T*>(buf.data()));
      pos += b.n;
      worker->submit([f, which, what, b = std::move(b)](
                         std::byte* p) { write_block((f->*which).get(), native<T>(), b, p, what); },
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

  // Written raw, contiguous: deflate on these two cost more than the whole event-stepper
  // run at 1.6e7 neurons (bench/SCALING.md). Every element is written (by finish()).
  {
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
    st.activation = create_dataset(g, "activation", H5T_NATIVE_INT32, st.dims, dcpl.get());
    st.weights = create_dataset(g, "weights", H5T_NATIVE_INT8, st.dims, dcpl.get());
  }

  if (st.n > compress_above) {
    const auto chunk = compressed_chunk(st.dims, 1);
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk");
    check(H5Pset_deflate(dcpl.get(), 1), "deflate");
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
  m.worker->rethrow_if_failed();
  if (m.finished) throw logic_error("wavefront for a finished run file field");
  m.push(m.neurons, true, neurons.data(), neurons.size());
  m.written += static_cast<std::int64_t>(neurons.size());
  m.push(m.offsets, false, &m.written, 1);
  ++m.cycles;
}

void run_file_writer::field_writer::finish(std::span<const std::int32_t> activation,
                                           std::span<const std::int8_t> weights) {
  if (weights.size() != impl_->st->n)
    throw logic_error("run file field '" + impl_->st->name + "': a weights array of " +
                      std::to_string(weights.size()) + " values for " +
                      std::to_string(impl_->st->n) + " neurons");
  finish(activation, [weights](index_t first, index_t n, std::int8_t* out) {
    std::memcpy(out, weights.data() + first, static_cast<std::size_t>(n));
  });
}

void run_file_writer::field_writer::finish(std::span<const std::int32_t> activation,
                                           const slot_fill& weights) {
  auto& m = *impl_;
  m.worker->rethrow_if_failed();
  if (m.finished) throw logic_error("run file field finished twice");
  if (activation.size() != m.st->n)
    throw logic_error("run file field '" + m.st->name + "': an activation array of " +
                      std::to_string(activation.size()) + " values for " + std::to_string(m.st->n) +
                      " neurons");
  field_state* f = m.st;
  // Ahead of the data in the queue: no zeros may land after it.
  m.worker->submit([f](std::byte*) { f->prefilling = false; });
  m.hand_over(m.neurons, true, true);
  m.hand_over(m.offsets, false, true);
  m.write_array<std::int32_t>(
      [activation](index_t first, index_t n, std::int32_t* out) {
        std::memcpy(out, activation.data() + first, static_cast<std::size_t>(n) * sizeof *out);
      },
      &field_state::activation, "activation");
  m.write_array<std::int8_t>(weights, &field_state::weights, "weights");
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
}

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
  try {
    attr_scalar<std::int64_t>(f, "format_version", run_file_format_version);
    attr_string(f, "wenn_version", WENN_VERSION);
    attr_string(f, "command_line", command_line);
    attr_string(f, "format", "wenn run file");
    // From here on only the writer thread calls HDF5.
    impl_->worker.start();
  } catch (...) {
    impl_->file.reset();
    std::error_code ec;
    std::filesystem::remove(impl_->tmp_path, ec);
    throw;
  }
}

run_file_writer::~run_file_writer() {
  if (!impl_) return;
  impl_->worker.abandon();
  if (impl_->committed) return;
  // The writer thread is gone: its ids are closed here, then the file is removed.
  impl_->fields.clear();
  impl_->states.clear();
  impl_->file.reset();
  std::error_code ec;
  std::filesystem::remove(impl_->tmp_path, ec);
}

const std::filesystem::path& run_file_writer::temporary_path() const {
  return impl_->tmp_path;
}

void run_file_writer::write_scenario(const std::string& text) {
  impl_->worker.rethrow_if_failed();
  impl* w = impl_.get();
  w->worker.submit([w, text](std::byte*) {
    handle t = string_type();
    handle sp(H5Screate(H5S_SCALAR), H5Sclose);
    handle ds(check(H5Dcreate2(w->file.get(), "scenario", t.get(), sp.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT),
                    "scenario"),
              H5Dclose);
    const char* p = text.c_str();
    check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "scenario");
  });
}

run_file_writer::field_writer&
run_file_writer::begin_field(const std::string& name, const field_meta& meta,
                             std::span<const std::uint8_t> occupancy) {
  impl_->worker.rethrow_if_failed();
  if (meta.dims.empty()) throw logic_error("run file field '" + name + "' without axes");
  for (const auto& s : impl_->states)
    if (s->name == name) throw std::runtime_error("HDF5: create group fields/" + name);
  auto st = std::make_unique<field_state>();
  st->name = name;
  st->meta = meta;
  st->dims.assign(meta.dims.begin(), meta.dims.end());
  st->n = product(st->dims);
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
    const std::size_t k = std::min<std::size_t>(pool_target, 1 + st->n / buffer_entries);
    w->worker.submit([w, k](std::byte*) { w->worker.warm(k); });
  }
  impl_->states.push_back(std::move(st));
  w->worker.submit([w, f](std::byte*) { w->create_field(*f); });

  auto p = std::make_unique<field_writer::impl>();
  p->worker = &w->worker;
  p->st = f;
  p->cap = cap;
  const std::int64_t zero = 0;
  p->push(p->offsets, false, &zero, 1);
  impl_->fields.push_back(std::unique_ptr<field_writer>(new field_writer(std::move(p))));
  return *impl_->fields.back();
}

void run_file_writer::write_path(const std::string& robot, const std::string& kind,
                                 std::span<const double> xyz_rows,
                                 std::vector<std::pair<std::string, std::string>> text_attributes,
                                 std::size_t columns) {
  impl_->worker.rethrow_if_failed();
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

void run_file_writer::commit() {
  if (!impl_->worker.running()) throw logic_error("run file writer already closed");
  for (const auto& f : impl_->fields)
    if (!f->impl_->finished) throw logic_error("run file committed with an unfinished field");
  impl_->worker.rethrow_if_failed();
  impl* w = impl_.get();
  w->worker.finish_and_join([w] {
    w->states.clear();
    w->zeros.reset();
    check(H5Fclose(w->file.release()), "close");
  });
  impl_->worker.rethrow_if_failed();
  impl_->fields.clear();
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

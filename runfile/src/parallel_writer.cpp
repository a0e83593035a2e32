// The run file from every rank at once (parallel_writer.hpp): parallel HDF5 over MPI-IO,
// every dataset written collectively, each rank its own rows and wavefront parts.
#include "wenn/runfile/parallel_writer.hpp"

#include "run_file_writer_detail.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <system_error>
#include <unistd.h>

namespace wenn {

using namespace writer_detail;

namespace {

// At most this many bytes a rank hands one collective write: MPI-IO counts in int, and
// smaller calls keep the transfer buffers small.
constexpr hsize_t call_bytes = hsize_t{1} << 28;

// Collective transfers: every rank takes part in every call, with its own selection.
handle collective() {
  handle x(check(H5Pcreate(H5P_DATASET_XFER), "dxpl"), H5Pclose);
  check(H5Pset_dxpl_mpio(x.get(), H5FD_MPIO_COLLECTIVE), "collective transfer");
  return x;
}

// A contiguous dataset whose every element is written.
handle raw_dataset(hid_t parent, const char* name, hid_t type, std::span<const hsize_t> dims) {
  handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  return create_dataset(parent, name, type, dims, dcpl.get());
}

// Rows [r0, r1) of a dataset of shape dims (row = all but axis 0), from data, in as many
// collective calls as the largest rank's rows need: a rank with fewer (or none) selects
// nothing in the calls left.
void write_rows(hid_t ds, hid_t type, std::span<const hsize_t> dims, hsize_t r0, hsize_t r1,
                const void* data, const mpi::communicator& comm, const char* what) {
  hsize_t row = 1;
  for (std::size_t a = 1; a < dims.size(); ++a) row *= dims[a];
  const std::size_t esz = H5Tget_size(type);
  const hsize_t per_call = std::max<hsize_t>(1, call_bytes / std::max<hsize_t>(1, row * esz));
  const auto calls = comm.max(static_cast<std::int64_t>((r1 - r0 + per_call - 1) / per_call));
  const handle xfer = collective();
  const auto* bytes = static_cast<const std::byte*>(data);
  for (std::int64_t c = 0; c < calls; ++c) {
    const hsize_t a = std::min(r1, r0 + static_cast<hsize_t>(c) * per_call);
    const hsize_t b = std::min(r1, a + per_call);
    handle fs(check(H5Dget_space(ds), what), H5Sclose);
    const hsize_t n = (b - a) * row;
    const hsize_t mem_n = std::max<hsize_t>(n, 1);
    handle ms(check(H5Screate_simple(1, &mem_n, nullptr), what), H5Sclose);
    if (n == 0) {
      check(H5Sselect_none(fs.get()), what);
      check(H5Sselect_none(ms.get()), what);
    } else {
      std::vector<hsize_t> start(dims.size(), 0), count(dims.begin(), dims.end());
      start[0] = a;
      count[0] = b - a;
      check(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                                nullptr),
            what);
    }
    check(H5Dwrite(ds, type, ms.get(), fs.get(), xfer.get(),
                   n ? bytes + (a - r0) * row * esz : bytes),
          what);
  }
}

// This rank's parts of the wavefront log: piece k is lengths[k] entries at placed[k] of
// the file, one after the other in p.neurons. In calls of at most call_bytes a rank, each a
// union of whole pieces (a piece longer than that alone).
void write_pieces(hid_t ds, hid_t type, const wavefront_pieces& p, const mpi::communicator& comm) {
  const std::size_t esz = H5Tget_size(type);
  const std::size_t pieces = p.placed.size();
  // Where each call's pieces start (indices into placed), then the number of calls.
  std::vector<std::size_t> starts{0};
  hsize_t in_call = 0;
  for (std::size_t k = 0; k < pieces; ++k) {
    const auto len = static_cast<hsize_t>(p.lengths[k]);
    if (in_call > 0 && (in_call + len) * esz > call_bytes) {
      starts.push_back(k);
      in_call = 0;
    }
    in_call += len;
  }
  starts.push_back(pieces);
  const auto mine = static_cast<std::int64_t>(starts.size() - 1);
  const auto calls = comm.max(mine);
  const handle xfer = collective();
  const auto* bytes = p.neurons.data();
  for (std::int64_t c = 0; c < calls; ++c) {
    handle fs(check(H5Dget_space(ds), "neurons"), H5Sclose);
    hsize_t n = 0;
    if (c < mine) {
      bool first = true;
      for (std::size_t k = starts[static_cast<std::size_t>(c)];
           k < starts[static_cast<std::size_t>(c) + 1]; ++k) {
        const auto len = static_cast<hsize_t>(p.lengths[k]);
        if (len == 0) continue;
        const auto at = static_cast<hsize_t>(p.placed[k]);
        check(H5Sselect_hyperslab(fs.get(), first ? H5S_SELECT_SET : H5S_SELECT_OR, &at, nullptr,
                                  &len, nullptr),
              "neurons");
        first = false;
        n += len;
      }
    }
    const hsize_t mem_n = std::max<hsize_t>(n, 1);
    handle ms(check(H5Screate_simple(1, &mem_n, nullptr), "neurons"), H5Sclose);
    if (n == 0) {
      check(H5Sselect_none(fs.get()), "neurons");
      check(H5Sselect_none(ms.get()), "neurons");
    }
    check(H5Dwrite(ds, type, ms.get(), fs.get(), xfer.get(), bytes), "neurons");
    bytes += n * esz;
  }
}

} // namespace

struct parallel_run_file_writer::impl {
  const mpi::communicator* comm = nullptr;
  std::filesystem::path final_path, tmp_path;
  handle file;
  bool committed = false;
  // The field being written.
  field_meta meta;
  std::vector<hsize_t> dims, weight_dims;
  hsize_t r0 = 0, r1 = 0; // this rank's rows
  handle grp, wavefronts, neurons;
  hid_t index_type = H5T_NATIVE_INT64;
  hsize_t logged = 0; // entries in the log so far
  hsize_t batch = 1;  // one process's writer's batch, in entries
};

parallel_run_file_writer::parallel_run_file_writer(const std::filesystem::path& path,
                                                   const std::string& command_line,
                                                   const mpi::communicator& comm)
    : impl_(std::make_unique<impl>()) {
  h5::quiet();
  impl_->comm = &comm;
  impl_->final_path = path;
  const auto folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // Rank 0's process id names the temporary file, as one process's would.
  const std::int64_t pid = comm.broadcast(static_cast<std::int64_t>(::getpid()));
  impl_->tmp_path = temporary_path_for(path, pid);
  handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "fapl"), H5Pclose);
  check(H5Pset_fapl_mpio(fapl.get(), comm.native(), MPI_INFO_NULL), "MPI-IO");
  const hid_t f = H5Fcreate(impl_->tmp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  // Every rank learns whether every rank has the file open.
  if (comm.sum(f < 0 ? 1 : 0) > 0) {
    if (f >= 0) H5Fclose(f);
    if (comm.rank() == 0) std::remove(impl_->tmp_path.c_str());
    throw input_error(path.string() + ": cannot create the run file in " + folder.string());
  }
  impl_->file = handle(f, H5Fclose);
  root_attributes(f, command_line);
}

parallel_run_file_writer::~parallel_run_file_writer() {
  if (!impl_ || impl_->committed) return;
  // Not closed: closing is collective, and this rank may be the only one here. The
  // process ends soon after; the name goes now (every rank tries; one succeeds).
  (void)impl_->file.release();
  std::error_code ec;
  std::filesystem::remove(impl_->tmp_path, ec);
}

const std::filesystem::path& parallel_run_file_writer::temporary_path() const {
  return impl_->tmp_path;
}

void parallel_run_file_writer::begin_field(const std::string& name, const field_meta& meta,
                                           field_rows rows,
                                           std::span<const std::uint8_t> occupancy) {
  impl& w = *impl_;
  if (w.grp) throw logic_error("parallel run file: a field begun before the last one finished");
  w.meta = meta;
  w.grp = group(w.file.get(), "fields/" + name);
  const hid_t g = w.grp.get();
  field_attributes(g, meta);
  w.dims.assign(meta.dims.begin(), meta.dims.end());
  w.weight_dims = w.dims;
  if (meta.encoding.weights == weight_encoding::dense)
    w.weight_dims.push_back(static_cast<hsize_t>(meta.encoding.connectivity));
  const hsize_t row = product(std::span<const hsize_t>(w.dims).subspan(1));
  if (rows.first % static_cast<index_t>(row) != 0 || rows.count % static_cast<index_t>(row) != 0 ||
      occupancy.size() != static_cast<std::size_t>(rows.count))
    throw logic_error("parallel run file: a part that is not whole rows");
  w.r0 = static_cast<hsize_t>(rows.first) / row;
  w.r1 = w.r0 + static_cast<hsize_t>(rows.count) / row;

  handle occ = raw_dataset(g, "occupancy", H5T_NATIVE_UINT8, w.dims);
  write_rows(occ.get(), H5T_NATIVE_UINT8, w.dims, w.r0, w.r1, occupancy.data(), *w.comm,
             "occupancy");
  close_checked(occ, "occupancy");

  w.wavefronts = group(g, "wavefronts");
  w.index_type = narrow_wavefront_indices(static_cast<index_t>(product(w.dims))) ? H5T_NATIVE_UINT32
                                                                                 : H5T_NATIVE_INT64;
  // One process's writer hands the log over in batches of this many entries (a field's
  // neurons + 1 at most), and stores a log of fewer entries exact and contiguous, a longer
  // one extendible in chunks of one batch: the same here, so that the files are alike
  // down to their dataspaces.
  w.batch = std::min<hsize_t>(buffer_entries, std::max<hsize_t>(product(w.dims) + 1, 16));
  w.neurons.reset();
  w.logged = 0;
}

namespace {

// A log dataset as one process's writer makes it for `n` entries at least (see
// begin_field): exact for fewer than a batch, else extendible in chunks of one.
handle log_dataset(hid_t parent, const char* name, hid_t type, hsize_t n, hsize_t batch) {
  handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  handle sp;
  if (n < batch) {
    sp = handle(check(H5Screate_simple(1, &n, nullptr), "space"), H5Sclose);
  } else {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
    check(H5Pset_chunk(dcpl.get(), 1, &batch), "chunk");
    sp = handle(check(H5Screate_simple(1, &zero, &unlimited), "space"), H5Sclose);
  }
  return handle(
      check(H5Dcreate2(parent, name, type, sp.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), name),
      H5Dclose);
}

// Grows an extendible dataset to n (an exact one already is).
void grow(hid_t ds, hsize_t n) {
  handle sp(check(H5Dget_space(ds), "space"), H5Sclose);
  hsize_t now = 0, most = 0;
  H5Sget_simple_extent_dims(sp.get(), &now, &most);
  if (now != n) check(H5Dset_extent(ds, &n), "extend");
}

} // namespace

void parallel_run_file_writer::append_wavefronts(const wavefront_pieces& pieces, index_t total) {
  impl& w = *impl_;
  const auto m = static_cast<hsize_t>(total);
  if (m < w.logged) throw logic_error("parallel run file: a log that shrinks");
  if (!w.neurons) w.neurons = log_dataset(w.wavefronts.get(), "neurons", w.index_type, m, w.batch);
  if (m == w.logged) return;
  grow(w.neurons.get(), m);
  write_pieces(w.neurons.get(), w.index_type, pieces, *w.comm);
  w.logged = m;
}

void parallel_run_file_writer::finish_field(index_t cycles, std::span<const index_t> offsets,
                                            std::span<const std::byte> activation,
                                            std::span<const std::byte> weights) {
  impl& w = *impl_;
  const mpi::communicator& comm = *w.comm;
  if (offsets.empty() || static_cast<hsize_t>(offsets.back()) != w.logged)
    throw logic_error("parallel run file: offsets that do not end where the log does");
  if (!w.neurons)
    w.neurons = log_dataset(w.wavefronts.get(), "neurons", w.index_type, w.logged, w.batch);
  close_checked(w.neurons, "neurons");
  // The offsets, the same on every rank, from rank 0.
  const hsize_t c1 = offsets.size();
  handle off = log_dataset(w.wavefronts.get(), "offsets", H5T_NATIVE_INT64, c1, w.batch);
  grow(off.get(), c1);
  const std::array<hsize_t, 1> odims{c1};
  write_rows(off.get(), H5T_NATIVE_INT64, odims, 0, comm.rank() == 0 ? c1 : 0, offsets.data(), comm,
             "offsets");
  close_checked(off, "offsets");
  w.wavefronts.reset();

  const hid_t g = w.grp.get();
  const field_encoding& e = w.meta.encoding;
  handle act = raw_dataset(g, "activation", native(e.activation), w.dims);
  write_rows(act.get(), native(e.activation), w.dims, w.r0, w.r1, activation.data(), comm,
             "activation");
  close_checked(act, "activation");
  handle wt = raw_dataset(g, "weights", native(e.weight), w.weight_dims);
  write_rows(wt.get(), native(e.weight), w.weight_dims, w.r0, w.r1, weights.data(), comm,
             "weights");
  close_checked(wt, "weights");
  attr_scalar<std::int64_t>(g, "cycles", cycles);
  w.grp.reset();
}

void parallel_run_file_writer::commit() {
  const mpi::communicator& comm = *impl_->comm;
  check(H5Fclose(impl_->file.release()), "close");
  std::int64_t failed = 0;
  std::string why;
  if (comm.rank() == 0) {
    std::error_code ec;
    std::filesystem::rename(impl_->tmp_path, impl_->final_path, ec);
    failed = ec ? 1 : 0;
    why = ec.message();
  }
  if (comm.broadcast(failed) != 0)
    throw input_error(impl_->final_path.string() + ": cannot write the run file" +
                      (why.empty() ? std::string() : " (" + why + ")"));
  impl_->committed = true;
}

} // namespace wenn

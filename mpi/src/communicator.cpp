#include "wenn/mpi/communicator.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <string>

namespace wenn::mpi {
namespace {

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw std::runtime_error(std::string("MPI: ") + what + ": " +
                           std::string(text, static_cast<std::size_t>(len)));
}

// The tags of the two halo messages: which halo of the receiver the rows go to.
constexpr int to_high_halo = 1, to_low_halo = 2;

using clock = std::chrono::steady_clock;
double since(clock::time_point t0) {
  return std::chrono::duration<double>(clock::now() - t0).count();
}

} // namespace

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

session::session(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "init");
  // Errors come back as codes (check() throws): a rank reports its own failure once,
  // then ends the world (communicator::abort) instead of MPI's own abort banner alone.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

session::~session() {
  MPI_Finalize();
}

communicator::communicator() : comm_(MPI_COMM_WORLD) {}

int communicator::rank() const {
  int r = 0;
  check(MPI_Comm_rank(comm_, &r), "rank");
  return r;
}

int communicator::size() const {
  int s = 0;
  check(MPI_Comm_size(comm_, &s), "size");
  return s;
}

void communicator::exchange(int below, int above, std::span<const std::byte> to_below,
                            std::span<const std::byte> to_above, std::vector<std::byte>& from_below,
                            std::vector<std::byte>& from_above, exchange_stats& stats) const {
  const auto t0 = clock::now();
  MPI_Request sends[2];
  int n = 0;
  // The first row goes to the rank below as its high halo; the last row to the rank
  // above as its low halo. Messages between two ranks with one tag arrive in order, one a
  // cycle, so cycles never mix.
  if (below >= 0)
    check(MPI_Isend(to_below.data(), static_cast<int>(to_below.size()), MPI_BYTE, below,
                    to_high_halo, comm_, &sends[n++]),
          "send");
  if (above >= 0)
    check(MPI_Isend(to_above.data(), static_cast<int>(to_above.size()), MPI_BYTE, above,
                    to_low_halo, comm_, &sends[n++]),
          "send");
  // The rank below sends its last row to this rank's low halo, the rank above its first.
  from_below.clear();
  from_above.clear();
  if (below >= 0) receive(below, to_low_halo, from_below);
  if (above >= 0) receive(above, to_high_halo, from_above);
  check(MPI_Waitall(n, sends, MPI_STATUSES_IGNORE), "wait");
  stats.messages += n;
  stats.bytes += static_cast<std::int64_t>((below >= 0 ? to_below.size() : 0) +
                                           (above >= 0 ? to_above.size() : 0));
  stats.halo_seconds += since(t0);
}

std::vector<std::int64_t> communicator::allgather(std::span<const std::int64_t> values) const {
  std::vector<std::int64_t> all(values.size() * static_cast<std::size_t>(size()));
  check(MPI_Allgather(values.data(), static_cast<int>(values.size()), MPI_INT64_T, all.data(),
                      static_cast<int>(values.size()), MPI_INT64_T, comm_),
        "allgather");
  return all;
}

void communicator::allgather_bytes(std::span<const std::byte> mine, std::span<std::byte> all,
                                   std::span<const std::int64_t> counts) const {
  // MPI counts in int: a rank's part past 2 GiB goes in pieces, every rank taking part
  // in each piece.
  const int n = size();
  const std::int64_t piece = std::max<std::int64_t>(1, (std::int64_t{1} << 30) / n);
  std::int64_t largest = 0;
  for (const auto c : counts) largest = std::max(largest, c);
  std::vector<int> cnt(static_cast<std::size_t>(n)), at(static_cast<std::size_t>(n));
  std::vector<std::int64_t> start(static_cast<std::size_t>(n), 0);
  for (int p = 1; p < n; ++p)
    start[static_cast<std::size_t>(p)] =
        start[static_cast<std::size_t>(p) - 1] + counts[static_cast<std::size_t>(p) - 1];
  // One Allgatherv a piece, each with its own buffer: displacements are ints as well.
  std::vector<std::byte> buf;
  for (std::int64_t off = 0; off < std::max<std::int64_t>(largest, 1); off += piece) {
    int total = 0;
    for (int p = 0; p < n; ++p) {
      const auto up = static_cast<std::size_t>(p);
      cnt[up] = static_cast<int>(std::clamp<std::int64_t>(counts[up] - off, 0, piece));
      at[up] = total;
      total += cnt[up];
    }
    buf.resize(static_cast<std::size_t>(total));
    const int mine_n = cnt[static_cast<std::size_t>(rank())];
    check(MPI_Allgatherv(mine.data() +
                             std::min<std::int64_t>(off, static_cast<std::int64_t>(mine.size())),
                         mine_n, MPI_BYTE, buf.data(), cnt.data(), at.data(), MPI_BYTE, comm_),
          "allgatherv");
    for (int p = 0; p < n; ++p) {
      const auto up = static_cast<std::size_t>(p);
      std::copy_n(buf.begin() + at[up], cnt[up], all.begin() + start[up] + off);
    }
  }
}

namespace {

int int_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw logic_error("mpi: a message of more than 2^31 bytes");
  return static_cast<int>(n);
}

} // namespace

void communicator::gather_bytes(std::span<const std::byte> mine, std::span<std::byte> all,
                                std::span<const std::int64_t> counts, int root) const {
  std::vector<int> cnt, at;
  std::size_t total = 0;
  for (const auto c : counts) {
    at.push_back(int_count(total));
    cnt.push_back(int_count(static_cast<std::size_t>(c)));
    total += static_cast<std::size_t>(c);
  }
  int_count(total);
  if (rank() == root && all.size() < total) throw logic_error("mpi: gather into too small a span");
  check(MPI_Gatherv(mine.data(), int_count(mine.size()), MPI_BYTE, all.data(), cnt.data(),
                    at.data(), MPI_BYTE, root, comm_),
        "gatherv");
}

void communicator::broadcast_bytes(std::vector<std::byte>& bytes, int root) const {
  std::int64_t n = static_cast<std::int64_t>(bytes.size());
  check(MPI_Bcast(&n, 1, MPI_INT64_T, root, comm_), "broadcast");
  bytes.resize(static_cast<std::size_t>(n));
  check(MPI_Bcast(bytes.data(), int_count(bytes.size()), MPI_BYTE, root, comm_), "broadcast");
}

void communicator::send(int to, int tag, std::span<const std::byte> bytes) const {
  check(MPI_Send(bytes.data(), int_count(bytes.size()), MPI_BYTE, to, tag, comm_), "send");
}

void communicator::receive(int from, int tag, std::vector<std::byte>& out) const {
  MPI_Status st;
  check(MPI_Probe(from, tag, comm_, &st), "probe");
  int count = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &count), "count");
  out.resize(static_cast<std::size_t>(count)); // keeps its room from one message to the next
  check(MPI_Recv(out.data(), count, MPI_BYTE, from, tag, comm_, MPI_STATUS_IGNORE), "receive");
}

std::int64_t communicator::sum(std::int64_t v) const {
  std::int64_t out = 0;
  check(MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "allreduce");
  return out;
}

std::int64_t communicator::max(std::int64_t v) const {
  std::int64_t out = 0;
  check(MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_MAX, comm_), "allreduce");
  return out;
}

std::int64_t communicator::broadcast(std::int64_t v, int root) const {
  check(MPI_Bcast(&v, 1, MPI_INT64_T, root, comm_), "broadcast");
  return v;
}

void communicator::barrier() const {
  check(MPI_Barrier(comm_), "barrier");
}

void communicator::abort(int code) const {
  MPI_Abort(comm_, code);
  std::_Exit(code); // MPI_Abort does not return; should it, end this rank anyway
}

} // namespace wenn::mpi

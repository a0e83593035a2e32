#pragma once
// The MPI world a field is split over, as wenn uses it: started once per process when an
// MPI launcher (mpirun) started it, and the few operations the slab run loop and the run
// file need. Every call is collective over the communicator unless it says otherwise.
#include "wenn/engine/shape.hpp"

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace wenn::mpi {

/// Whether an MPI launcher started this process (Open MPI's mpirun sets
/// OMPI_COMM_WORLD_SIZE; PMI_SIZE and PMIX_RANK cover other launchers). A process started
/// on its own never initialises MPI.
bool launched_by_mpirun();

/// MPI_Init_thread on construction (the main thread alone calls MPI: funneled), and
/// MPI_Finalize on destruction.
class session {
public:
  session(int& argc, char**& argv);
  ~session();
  session(const session&) = delete;
  session& operator=(const session&) = delete;
};

/// What the halo exchange cost, on this rank: for bench/README.md.
struct exchange_stats {
  std::int64_t cycles = 0;
  std::int64_t messages = 0; ///< halo messages sent
  std::int64_t bytes = 0;    ///< halo bytes sent
  double halo_seconds = 0;   ///< in the halo exchange
  double agree_seconds = 0;  ///< in the per-cycle allgather
};

class communicator {
public:
  /// MPI_COMM_WORLD.
  communicator();
  explicit communicator(MPI_Comm c) : comm_(c) {}
  int rank() const;
  int size() const;
  MPI_Comm native() const { return comm_; }

  /// Sends to_below to rank `below` and to_above to rank `above` (-1: none), and
  /// receives what they sent this rank: `below` sends its last row (into this rank's low
  /// halo), `above` its first. Not collective: between neighbours.
  void exchange(int below, int above, std::span<const std::byte> to_below,
                std::span<const std::byte> to_above, std::vector<std::byte>& from_below,
                std::vector<std::byte>& from_above, exchange_stats& stats) const;

  /// Every rank's `values` (the same count on each), rank after rank.
  std::vector<std::int64_t> allgather(std::span<const std::int64_t> values) const;
  /// Every rank's `mine` (counts[p] bytes from rank p, the same counts on every rank),
  /// rank after rank, into `all`.
  void allgather_bytes(std::span<const std::byte> mine, std::span<std::byte> all,
                       std::span<const std::int64_t> counts) const;
  /// Rank `root`'s `mine` (counts[p] bytes from rank p, the same counts on every rank),
  /// rank after rank, into `all` on root alone (elsewhere `all` is not touched).
  void gather_bytes(std::span<const std::byte> mine, std::span<std::byte> all,
                    std::span<const std::int64_t> counts, int root) const;
  /// Rank `root`'s `bytes` on every rank (resized to them).
  void broadcast_bytes(std::vector<std::byte>& bytes, int root) const;
  /// Point to point, blocking: `bytes` to rank `to` with `tag`, and what rank `from` sent
  /// this rank with `tag`, into `out` (messages between two ranks with one tag arrive in
  /// order). Tags 1 and 2 are the halo exchange's.
  void send(int to, int tag, std::span<const std::byte> bytes) const;
  void receive(int from, int tag, std::vector<std::byte>& out) const;
  std::int64_t sum(std::int64_t v) const;
  std::int64_t max(std::int64_t v) const;
  /// Rank `root`'s value on every rank.
  std::int64_t broadcast(std::int64_t v, int root = 0) const;
  void barrier() const;
  /// Ends every rank of the world with `code` (MPI_Abort): the way out for a rank that
  /// failed where the others wait for it.
  [[noreturn]] void abort(int code) const;

private:
  MPI_Comm comm_;
};

} // namespace wenn::mpi

#pragma once
// `wenn simulate` over MPI ranks (the MPI build only): the request of simulate.hpp, the
// field split into slabs along axis 0 (slab.hpp), one a rank, run by mpi::run_slab and
// written by every rank into one run file (parallel_writer.hpp). The file equals the
// one a single process writes for the request (tests/mpi).
#include "wenn/mpi/communicator.hpp"
#include "wenn/tools/coordinate.hpp"
#include "wenn/tools/plan.hpp"
#include "wenn/tools/simulate.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace wenn::tools {

struct slab_simulation {
  field_meta meta;
  run_result result; ///< the whole field's
  index_t goal = 0;
  std::optional<index_t> start;
  std::int64_t start_activation = 0; ///< the start's activation, on every rank
  index_t free_neurons = 0;
  int threads = 1;             ///< a rank's
  std::vector<index_t> bounds; ///< the slabs' row bounds (partition_rows)
  index_t owned = 0;           ///< this rank's neurons
  mpi::exchange_stats stats;   ///< this rank's halo exchange
  double field_seconds = 0, total_seconds = 0;
};

/// What a rank knows of the occupancy (non-zero = blocked): every row's free cells, its
/// own rows with their halos, and whether each cell the request names (the goal, then the
/// start) is blocked. A rank reading a map keeps only its rows (maps::read_map_strip).
struct slab_occupancy {
  std::vector<index_t> free_per_row;
  index_t first_row = 0;           ///< the first row `rows` holds
  std::vector<std::uint8_t> rows;  ///< C order from first_row: the slab's rows and halos
  std::vector<std::uint8_t> named; ///< per cell the request names: 1 blocked, 0 free
};

/// The slabs' row bounds every rank computes alike: rows weighed by their free cells for
/// the event stepper, by their cells for the sweep.
std::vector<index_t> slab_bounds(const shape& grid, stepper_mode mode,
                                 std::span<const index_t> free_per_row, int ranks);

/// The rows [lo, hi) of axis 0 slab `rank` holds with its halos, wrapping where axis 0
/// is periodic (lo may be -1 and hi past the extent: row r is r modulo it).
std::pair<index_t, index_t> held_rows(const shape& grid, std::span<const index_t> bounds, int rank);

/// An error some ranks have reported themselves (naming the rank) and every rank stops
/// with: the front end prints nothing more, and exits with exit_code().
class reported_error : public error {
public:
  reported_error(error_kind kind, const std::string& what, int exit_code)
      : error(kind, what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

private:
  int exit_code_;
};

/// Runs f on every rank of comm and agrees on how it went (collective). Where f threw on
/// every rank (the same request, the same error) the error is rethrown on every rank, for
/// rank 0 to report as one process would; where it threw on some ranks only (a machine
/// that lacks the file, or the memory), each of those says so on stderr, naming itself,
/// and every rank throws reported_error with the largest exit code among them.
void agree(const mpi::communicator& comm,
           const std::function<int(const std::exception&)>& exit_code_of,
           const std::function<void()>& f);

/// Runs the request over the ranks of comm, every rank with the same request. Errors the
/// request itself causes (a goal off the map) come from every rank alike; a rank whose
/// slab does not fit its memory says so and every rank throws reported_error; a rank that fails in
/// the run or the write says so on stderr, naming itself, removes the temporary file and ends every
/// rank (mpi::communicator::abort) with the exit code wenn gives that error. `on_cycle` as
/// run_options' (the whole field's counts); a rank's false cancels the run everywhere, and no file
/// is written.
/// With rq.occupancy, whole on every rank; or with `occ`, each rank's part of it.
std::unique_ptr<slab_simulation>
simulate_slabs(const simulation_request& rq, const slab_occupancy* occ,
               const mpi::communicator& comm, std::function<bool(const cycle_report&)> on_cycle,
               const std::function<int(const std::exception&)>& exit_code_of);

/// `wenn plan`'s robots' fields over the ranks of comm: every rank builds the robot's
/// whole C-space alike (the planner is deterministic), makes and runs only its slab of
/// the field (mpi::run_slab), and the steepest descent goes from slab to slab; rank 0's
/// writer copies the occupancy it holds and takes the final arrays block by block.
/// `progress(free)` gives a field's on_cycle (may be null). A rank that fails here says so
/// and ends every rank, as simulate_slabs does.
robot_solver
robot_slab_solver(const mpi::communicator& comm,
                  std::function<std::function<bool(const cycle_report&)>(index_t)> progress,
                  std::function<int(const std::exception&)> exit_code_of);

/// `wenn plan`'s coordination groups over the ranks of comm, each rank holding only its
/// slab of rows of the coordination space (axis 0, weighed as slab_bounds weighs them):
/// it makes its rows of the diagram (coordination::diagram_rows), its part of the field,
/// runs it (mpi::run_slab), and the schedule's passes go from slab to slab
/// (coordination::reach_from, reach_to, descend): every rank ends with the same schedule
/// as one process. Rank 0, which alone has a writer, takes every wavefront and the final
/// arrays block by block as its writer asks for them, and the whole occupancy (one byte a
/// cell) for the writer to copy. Each rank guards its own slab's memory (tools::agree).
group_solver slab_solver(const mpi::communicator& comm,
                         std::function<std::function<bool(const cycle_report&)>(index_t)> progress,
                         std::function<int(const std::exception&)> exit_code_of);

/// The way out for a rank that failed where the others may not have: says so on stderr,
/// naming itself ("wenn: rank R of P: what"), removes the file remove_on_termination
/// watches and ends every rank with `code` (mpi::communicator::abort).
[[noreturn]] void fail_alone(const mpi::communicator& comm, const std::exception& e, int code);

/// Removes `path` and ends the process on SIGTERM or SIGINT (mpirun's way of ending the
/// other ranks when one dies, which leaves them blocked where no flag is checked); an
/// empty path: no more.
void remove_on_termination(const std::filesystem::path& path);

} // namespace wenn::tools

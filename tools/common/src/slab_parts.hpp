#pragma once
// What `wenn simulate` and `wenn plan` over MPI ranks both make of a slab
// (simulate_mpi.cpp, plan_mpi.cpp): its field, its rows' free cells, and the whole
// wavefronts for rank 0's sink.
#include "wenn/engine/slab.hpp"
#include "wenn/mpi/communicator.hpp"
#include "wenn/mpi/run.hpp"
#include "wenn/sapf/sapf.hpp"
#include "wenn/tools/simulate.hpp"

#include <optional>
#include <span>
#include <vector>

namespace wenn::tools {

/// Every row's free cells (along axis 0) of an occupancy over `grid` (non-zero = blocked).
inline std::vector<index_t> free_cells_per_row(const shape& grid,
                                               std::span<const std::uint8_t> occupancy) {
  const index_t rows = grid.dim(0), row = grid.size() / rows;
  std::vector<index_t> free(static_cast<std::size_t>(rows));
  for (index_t r = 0; r < rows; ++r)
    free[static_cast<std::size_t>(r)] = free_cells(
        occupancy.subspan(static_cast<std::size_t>(r * row), static_cast<std::size_t>(row)));
  return free;
}

/// A slab's field (nothing for an empty slab) over `held`, the occupancy of the rows it
/// holds (non-zero = blocked), the goal wherever the slab holds it: the obstacles' unit
/// inhibitory input and the goal's excitatory one, as sapf::map_cspace gives a whole field.
inline std::optional<sapf::sapf_field> slab_field(const slab& s, int order, index_t goal,
                                                  std::span<const std::uint8_t> held) {
  std::optional<sapf::sapf_field> f;
  if (s.empty()) return f;
  if (static_cast<index_t>(held.size()) != s.local_shape().size())
    throw logic_error("slab_field: the rows given are not the slab's");
  f.emplace(s.local_shape(), order);
  auto alpha = f->inhibitory();
  for (std::size_t i = 0; i < held.size(); ++i) alpha[i] = held[i] ? 1 : 0;
  for (const index_t j : s.locals_of(goal)) f->excitatory()[static_cast<std::size_t>(j)] = 1;
  return f;
}

// The whole wavefront from every rank's part, on rank 0 alone, for a sink that takes
// whole wavefronts (the run file writer of `wenn plan` over ranks, which rank 0 holds).
// Collective: every rank gathers, and only rank 0 holds the wavefront, for the moment
// its sink takes it.

class wavefronts_at_root : public mpi::slab_sink {
public:
  wavefronts_at_root(const mpi::communicator& comm, wavefront_sink* to) : comm_(comm), to_(to) {}
  void on_wavefront(std::span<const index_t> own, index_t, index_t total) override {
    const std::int64_t n = static_cast<std::int64_t>(own.size() * sizeof(index_t));
    const auto counts = comm_.allgather(std::span<const std::int64_t>(&n, 1));
    if (comm_.rank() == 0) wave_.resize(static_cast<std::size_t>(total));
    comm_.gather_bytes(std::as_bytes(own), std::as_writable_bytes(std::span<index_t>(wave_)),
                       counts, 0);
    if (to_ && comm_.rank() == 0) to_->on_wavefront(wave_);
  }

private:
  const mpi::communicator& comm_;
  wavefront_sink* to_;
  std::vector<index_t> wave_;
};

} // namespace wenn::tools

#pragma once
// The whole wavefront from every rank's part, on rank 0 alone, for a sink that takes
// whole wavefronts (the run file writer of `wenn plan` over ranks, which rank 0 holds).
// Collective: every rank gathers, and only rank 0 holds the wavefront, for the moment
// its sink takes it.
#include "wenn/mpi/communicator.hpp"
#include "wenn/mpi/run.hpp"

#include <vector>

namespace wenn::tools {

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

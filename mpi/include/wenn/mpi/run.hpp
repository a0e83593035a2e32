#pragma once
// One run of a field split over the ranks of a communicator, a slab each (slab.hpp):
// every rank steps its slab (part_stepper), sends the rows its neighbours hold as halos,
// takes theirs, and all agree on the wavefront's size, cycle by cycle, until the first
// cycle in which no rank's neurons turned active (the equilibrium), the cycle budget or a
// cancellation on any rank. Each rank's wavefront is the whole field's restricted to its
// rows, so the whole wavefront is the ranks' in rank order: the same as run() on the
// whole field in one process, bit for bit (tests/mpi).
#include "wenn/engine/part.hpp"
#include "wenn/mpi/communicator.hpp"

#include <chrono>
#include <cstring>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace wenn::mpi {

/// Receives this rank's part of every wavefront, in whole-field indices (ascending), with
/// where it lies in the whole wavefront: `before` neurons of lower ranks precede it, of
/// `total` in all.
class slab_sink {
public:
  virtual ~slab_sink() = default;
  virtual void on_wavefront(std::span<const index_t> own, index_t before, index_t total) = 0;
};

/// run_options (mode, cycle budget, kernel, on_cycle: the whole field's counts; false on
/// any rank cancels the run on every rank, one cycle later), its wavefront_sink unused:
/// a slab's wavefronts go to a slab_sink.
struct slab_run_options {
  run_options run;
  slab_sink* sink = nullptr;
};

/// run_result for the whole field, the same on every rank; `stats` the exchange's costs
/// on this rank. `f` is the slab's field (nothing for an empty slab, which still takes
/// part in every agreement).
template <neuron_model M>
run_result run_slab(field<M>* f, const slab& s, std::span<const index_t> bounds, bool periodic0,
                    const execution_context& ctx, const slab_run_options& opt,
                    const communicator& comm, exchange_stats& stats) {
  using A = typename M::activation_type;
  using entry = halo_entry<A>;
  const index_t whole_neurons = s.row_size() * bounds.back();
  std::optional<part_stepper<M>> stepper;
  if (f)
    stepper.emplace(*f, ctx, opt.run.mode, owned_range{s.owned_lo(), s.owned_hi(), whole_neurons},
                    opt.run.kernel);
  const halo_peers peers = peers_of(bounds, comm.rank(), periodic0);
  run_result r;
  r.active = comm.sum(stepper ? stepper->active_at_start() : 0);
  std::vector<entry> to_below, to_above;
  std::vector<std::byte> from_below, from_above;
  std::vector<index_t> own, local;
  std::vector<A> xs;
  index_t updates = 0;
  bool cancel = false;
  const auto as_bytes = [](const std::vector<entry>& v) {
    return std::span<const std::byte>(reinterpret_cast<const std::byte*>(v.data()),
                                      v.size() * sizeof(entry));
  };
  const auto as_entries = [](const std::vector<std::byte>& v) {
    return std::span<const entry>(reinterpret_cast<const entry*>(v.data()),
                                  v.size() / sizeof(entry));
  };
  while (true) {
    if (opt.run.max_cycles >= 0 && r.cycles_run >= opt.run.max_cycles) {
      r.status = run_status::cycle_budget;
      break;
    }
    own.clear();
    to_below.clear();
    to_above.clear();
    if (stepper) {
      const auto& wave = stepper->cycle();
      updates += stepper->updates_per_cycle();
      for (const index_t j : wave) own.push_back(s.to_global(j));
      outgoing_halo<A>(s, wave, f->activation(), to_below, to_above);
    }
    ++r.cycles_run;
    ++stats.cycles;
    comm.exchange(peers.below, peers.above, as_bytes(to_below), as_bytes(to_above), from_below,
                  from_above, stats);
    if (stepper) {
      incoming_halo<A>(s, as_entries(from_below), as_entries(from_above), local, xs);
      stepper->inject(local, xs);
    }
    // One agreement a cycle: every rank's count (the whole wavefront, and where this
    // rank's part lies in it) and whether any rank cancelled after the cycle before.
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t mine[2] = {static_cast<std::int64_t>(own.size()), cancel ? 1 : 0};
    const auto all = comm.allgather(mine);
    stats.agree_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    index_t total = 0, before = 0;
    bool any_cancel = false;
    for (int p = 0; p < comm.size(); ++p) {
      const index_t c = all[2 * static_cast<std::size_t>(p)];
      if (p < comm.rank()) before += c;
      total += c;
      any_cancel = any_cancel || all[2 * static_cast<std::size_t>(p) + 1] != 0;
    }
    if (any_cancel) {
      r.status = run_status::cancelled;
      break;
    }
    if (total == 0) break; // equilibrium: no rank's neurons turned active
    ++r.wavefronts;
    r.active += total;
    if (opt.sink) opt.sink->on_wavefront(own, before, total);
    if (opt.run.on_cycle && !opt.run.on_cycle({r.wavefronts, total, r.active})) cancel = true;
  }
  if (stepper) stepper->finish();
  r.neuron_updates = comm.sum(updates);
  return r;
}

} // namespace wenn::mpi

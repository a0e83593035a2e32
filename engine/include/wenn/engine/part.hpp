#pragma once
// One slab of a field split over several processes (slab.hpp), stepped cycle by cycle
// by whoever moves the halos between them: the MPI runner (mpi/), or a test that holds
// every slab in one process. Either stepper, evaluating only the slab's owned neurons;
// after each cycle the caller hands it the halo's changes (inject) before the next. A
// slab's own wavefront is the whole field's wavefront restricted to its rows, so the
// slabs' wavefronts, in slab order, are the whole field's.
#include "wenn/engine/run.hpp"
#include "wenn/engine/slab.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace wenn {

template <neuron_model M>
class part_stepper {
public:
  using A = typename M::activation_type;

  /// f: the slab's own field (slab::local_shape), its state that of the whole field's
  /// rows, halos included.
  part_stepper(field<M>& f, const execution_context& ctx, stepper_mode mode, owned_range own,
               kernel_choice kernel = kernel_choice::automatic) {
    if (f.grid_shape().rank() > detail::max_rank)
      throw input_error("fields of more than 16 dimensions are not supported");
    if (mode == stepper_mode::sweep) {
      sweep_.emplace(f, ctx, kernel == kernel_choice::automatic, own);
      active_ = detail::active_in(f, ctx, own.lo, own.hi < 0 ? f.size() : own.hi);
      return;
    }
    if constexpr (wavefront_local_model<M>) {
      if (f.size() <= static_cast<index_t>(std::numeric_limits<std::uint32_t>::max())) {
        narrow_.emplace(f, ctx, own);
        active_ = narrow_->active_at_start();
      } else {
        wide_.emplace(f, ctx, own);
        active_ = wide_->active_at_start();
      }
    } else {
      throw input_error("the event stepper needs a wavefront-local neuron model");
    }
  }

  /// One cycle: the owned neurons that turned active, local indices, ascending.
  const std::vector<index_t>& cycle() {
    if (sweep_) return sweep_->cycle();
    if constexpr (wavefront_local_model<M>) {
      if (narrow_) return narrow_->cycle();
      return wide_->cycle();
    }
    throw logic_error("part_stepper without a stepper");
  }

  /// The halo's new activations (local indices), between cycles.
  void inject(std::span<const index_t> local, std::span<const A> xs) {
    if (sweep_) return sweep_->inject(local, xs);
    if constexpr (wavefront_local_model<M>) {
      if (narrow_) return narrow_->inject(local, xs);
      wide_->inject(local, xs);
    }
  }

  index_t updates_per_cycle() const {
    if (sweep_) return sweep_->updates_per_cycle();
    if constexpr (wavefront_local_model<M>) {
      if (narrow_) return narrow_->updates_per_cycle();
      return wide_->updates_per_cycle();
    }
    return 0;
  }

  /// Owned neurons active when the stepper was made.
  index_t active_at_start() const { return active_; }

  /// The event stepper's weight codes into the field (run() does this at the end of a
  /// run); nothing for the sweep.
  void finish() {
    if constexpr (wavefront_local_model<M>) {
      if (narrow_) narrow_->finish();
      if (wide_) wide_->finish();
    }
  }

private:
  // The event stepper's type only where the model allows it.
  template <class J, bool = wavefront_local_model<M>>
  struct event_of {
    using type = int;
  };
  template <class J>
  struct event_of<J, true> {
    using type = detail::event_stepper<M, J>;
  };
  template <class J>
  using event = typename event_of<J>::type;
  std::optional<detail::sweep_stepper<M>> sweep_;
  std::optional<event<std::uint32_t>> narrow_;
  std::optional<event<index_t>> wide_;
  index_t active_ = 0;
};

/// A neuron a slab sends a peer after a cycle: its place in its row and its activation.
template <class A>
struct halo_entry {
  index_t offset;
  A x;
};

/// What slab s sends after a cycle whose owned wavefront was `wave` (local, ascending):
/// the entries in its first owned row, for the peer below (its high halo row), and in its
/// last owned row, for the peer above (its low halo row); each left empty where there is
/// no such peer. A neuron changes only as it turns active (turns_active_at_once), so the
/// wavefront is all of a row's change.
template <class A>
void outgoing_halo(const slab& s, std::span<const index_t> wave, std::span<const A> x,
                   std::vector<halo_entry<A>>& to_below, std::vector<halo_entry<A>>& to_above) {
  to_below.clear();
  to_above.clear();
  if (s.empty() || s.whole()) return;
  const index_t lo = s.owned_lo(), hi = s.owned_hi(), row = s.row_size();
  if (s.low_halo())
    for (auto it = wave.begin(); it != wave.end() && *it < lo + row; ++it)
      to_below.push_back({*it - lo, x[static_cast<std::size_t>(*it)]});
  if (s.high_halo()) {
    auto it = std::lower_bound(wave.begin(), wave.end(), hi - row);
    for (; it != wave.end(); ++it)
      to_above.push_back({*it - (hi - row), x[static_cast<std::size_t>(*it)]});
  }
}

/// Entries a peer sent into local indices and values of slab s: from the peer below
/// (its last row) into the low halo row, from the peer above into the high one.
template <class A>
void incoming_halo(const slab& s, std::span<const halo_entry<A>> from_below,
                   std::span<const halo_entry<A>> from_above, std::vector<index_t>& local,
                   std::vector<A>& xs) {
  local.clear();
  xs.clear();
  for (const auto& e : from_below) {
    local.push_back(s.low_halo_at() + e.offset);
    xs.push_back(e.x);
  }
  for (const auto& e : from_above) {
    local.push_back(s.high_halo_at() + e.offset);
    xs.push_back(e.x);
  }
}

/// Slab s's part of a whole field's state: its rows, halos included, of x, w (in the
/// field's layout) and both inputs, copied from `whole` into `part` (a field of
/// s.local_shape() and the same neighbourhood).
template <neuron_model M>
void copy_slab(const field<M>& whole, const slab& s, field<M>& part) {
  const index_t row = s.row_size();
  const auto wb = whole.weight_bytes().size() / static_cast<std::size_t>(whole.size());
  for (index_t r = 0; r < part.grid_shape().dim(0); ++r) {
    const auto from = static_cast<std::size_t>(s.global_row(r) * row);
    const auto to = static_cast<std::size_t>(r * row);
    const auto n = static_cast<std::size_t>(row);
    std::copy_n(whole.activation().begin() + from, n, part.activation().begin() + to);
    std::copy_n(whole.inhibitory().begin() + from, n, part.inhibitory().begin() + to);
    std::copy_n(whole.excitatory().begin() + from, n, part.excitatory().begin() + to);
    std::copy_n(whole.weight_bytes().begin() + from * wb, n * wb,
                part.weight_bytes().begin() + to * wb);
  }
}

} // namespace wenn

#pragma once
// The event stepper: each cycle evaluates only the neurons next to the last wavefront
// (the thesis's list emulation, Figure 3.3), O(N) over a run. Valid for
// wavefront_local_model; it gives the same field as the sweep.
#include "wenn/engine/buffer.hpp"
#include "wenn/engine/detail/block_partition.hpp"
#include "wenn/engine/detail/cell_codes.hpp"
#include "wenn/engine/detail/connectivity.hpp"
#include "wenn/engine/detail/field_walk.hpp"
#include "wenn/engine/detail/sorted_merge.hpp"
#include "wenn/engine/errors.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/neuron_model.hpp"
#include "wenn/engine/slab.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace wenn::detail {

/// Hints the cache that p will be read soon (a no-op where the compiler has no builtin).
inline void prefetch(const void* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

/// J: the type the search's lists hold a neuron's index in, std::uint32_t where the field
/// has fewer than 2^32 neurons (run() chooses): the lists of a long wavefront are most of
/// what the stepper holds beside the field at high rank (bench/README.md, "Bytes per
/// neuron").
template <wavefront_local_model M, class J = index_t>
class event_stepper {
  static_assert(std::is_integral_v<J> && sizeof(J) <= sizeof(index_t));

public:
  using A = typename M::activation_type;
  using W = typename M::weight_type;
  using I = typename M::input_type;

  /// own: the neurons to evaluate (all, unless the field is one slab of a larger one:
  /// slab.hpp); the others, held frozen, change only through inject().
  event_stepper(field<M>& f, const execution_context& ctx, owned_range own = {})
      : f_(f), ctx_(ctx), alpha_(f.inhibitory().data()), beta_(f.excitatory().data()) {
    const index_t N = f.size();
    const index_t lo = own.lo, hi = own.hi < 0 ? N : own.hi;
    const A* x = f.activation().data();
    const I* alpha = alpha_;
    const I* beta = beta_;
    // The weights in the field's layout (n weights or one connection a neuron): all the
    // first pass asks is whether a neuron's bytes are all 0.
    const std::uint8_t* w = f.weight_bytes().data();
    const index_t wb = static_cast<index_t>(f.weight_bytes().size()) / std::max<index_t>(N, 1);
    const int n = f.connectivity();
    // One byte per neuron (its cell, cell_codes.hpp) holds all the stepper asks of a
    // neuron besides x: at large N every array a neuron reads is one more cache miss.
    // On huge pages (byte_buffer), which fault in faster; the loop below writes every cell.
    cell_memory_ = byte_buffer(static_cast<std::size_t>(N));
    cells_ = reinterpret_cast<std::uint8_t*>(cell_memory_.data());
    std::uint8_t* cl = cells_;
    parts_.resize(static_cast<std::size_t>(std::max(1, ctx.threads())));
    for (auto& pt : parts_) pt.resize(n);
    // First cycle: only inactive neurons that are excited or next to an active one can
    // change (wavefront_local_model: in a fresh field, the excited ones); they go to
    // part 0, slot 0, ascending. In parallel blocks, since this pass is the first touch
    // of the cells' pages.
    std::vector<std::vector<index_t>> first_lists(chunks_of(N));
    std::vector<index_t> actives(chunks_of(N), 0);
    for_each_chunk(ctx, N, [&](std::size_t b, index_t i0, index_t i1) {
      // Loops without branches over unaliased pointers (in their own block, as restrict
      // asks), which the compiler vectorises (-fopt-info-vec): this pass streams
      // through all of the field.
      unsigned weighted = 0;
      {
        const A* __restrict xr = x;
        const I* __restrict ar = alpha;
        const I* __restrict br = beta;
        const std::uint8_t* __restrict wr = w;
        std::uint8_t* __restrict cr = cl;
        index_t act = 0;
        for (index_t i = i0; i < i1; ++i) {
          act += (M::is_active(xr[i]) & (i >= lo) & (i < hi)) ? 1 : 0;
          // Neurons outside the owned range are never evaluated: frozen, as far as the
          // search is concerned.
          cr[i] = static_cast<std::uint8_t>(
              ((M::frozen(xr[i], ar[i]) | (i < lo) | (i >= hi)) ? cell::frozen : 0) |
              (ar[i] != I{} ? cell::alpha : 0) | (br[i] != I{} ? cell::beta : 0));
        }
        actives[b] = act;
        // All weights 0 in the chunk, as in a fresh field, is one more such loop.
        for (index_t k = i0 * wb; k < i1 * wb; ++k) weighted |= wr[k] != 0 ? 1u : 0u;
      }
      // Frozen neurons are never evaluated, and their weights stay as they are.
      if (weighted != 0)
        for (index_t i = i0; i < i1; ++i)
          if (!(cl[i] & cell::frozen) &&
              !std::all_of(w + i * wb, w + (i + 1) * wb, [](std::uint8_t v) { return v == 0; }))
            cl[i] = static_cast<std::uint8_t>(cl[i] | cell::in_field << cell::code_shift);
      for (index_t i = i0; i < i1; ++i)
        if ((cl[i] & (cell::beta | cell::frozen)) == cell::beta) first_lists[b].push_back(i);
    });
    for (const index_t a : actives) active_ += a;
    cell::mark_borders(f.grid_shape(), cells_);
    if (active_ > 0) {
      for_each_chunk(ctx, N, [&](std::size_t b, index_t i0, index_t i1) {
        std::array<index_t, max_rank> cbuf{};
        const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f.grid_shape().rank()));
        std::array<A, max_neighbours> nx{};
        first_lists[b].clear(); // the excited ones again, in order with the others
        for (index_t i = i0; i < i1; ++i) {
          const unsigned m = cl[i];
          if (m & cell::frozen) continue;
          neighbours_of(i, m, n, x, c, nx.data());
          bool next_to_active = false;
          for (int s = 0; s < n; ++s)
            next_to_active |= M::is_active(nx[static_cast<std::size_t>(s)]);
          if (next_to_active || (m & cell::beta)) first_lists[b].push_back(i);
        }
      });
    }
    auto& first = parts_[0].found[0];
    for (const auto& e : first_lists)
      for (const index_t i : e) first.push_back({static_cast<J>(i), A{}});
    parts_[0].count[0] = first.size();
    seeded_ = true;
    for (const index_t d : f.hood().deltas()) reach_ = std::max(reach_, d < 0 ? -d : d);
    // The neuron itself and its neighbours with no step along the last axis: between
    // them, the cache lines of every neighbour but near a line's ends.
    const int last = f.grid_shape().rank() - 1;
    line_deltas_.push_back(0);
    for (int s = 0; s < n; ++s)
      if (f.hood().offset(s)[static_cast<std::size_t>(last)] == 0)
        line_deltas_.push_back(f.hood().deltas()[static_cast<std::size_t>(s)]);
    // Prefetching pays only once the state no longer fits the caches; below that it is
    // pure overhead (where the threshold comes from: bench/README.md).
    prefetch_ = N >= (index_t{1} << 18);
    for (int a = 0; a < f.grid_shape().rank(); ++a) wraps_ = wraps_ || f.grid_shape().periodic(a);
  }

  const std::vector<index_t>& cycle() {
    if (finished_) throw logic_error("event_stepper::cycle after finish");
    return with_connectivity(f_.connectivity(), [&](auto nn) -> const std::vector<index_t>& {
      return cycle_n<decltype(nn)::value>();
    });
  }

  index_t updates_per_cycle() const { return evaluated_; }

  /// Sets the activations of neurons outside the owned range (a slab's halo, from the
  /// process that owns them) after a cycle; those that are active join the last
  /// wavefront, so that the next cycle evaluates their owned neighbours. A
  /// turns_active_at_once model changes a neuron only as it turns active, so these are
  /// the halo's whole change.
  void inject(std::span<const index_t> local, std::span<const A> xs) {
    A* x = f_.activation().data();
    injected_.clear();
    for (std::size_t q = 0; q < local.size(); ++q) {
      x[local[q]] = xs[q];
      if (M::is_active(xs[q])) injected_.push_back(local[q]);
    }
    if (injected_.empty()) return;
    std::sort(injected_.begin(), injected_.end());
    spare_wave_.resize(wave_.size() + injected_.size());
    std::merge(wave_.begin(), wave_.end(), injected_.begin(), injected_.end(), spare_wave_.begin());
    wave_.swap(spare_wave_);
  }

  /// Active neurons when the stepper was made. Where there are some (a run that stopped
  /// on its cycle budget, say), the first cycle also evaluates the inactive neighbours
  /// of active neurons: the last wavefront is not known, and they are a superset of its
  /// neighbours.
  index_t active_at_start() const { return active_; }

  /// Writes the weights kept in codes into the field; the last call, after which cycle()
  /// throws. run() ends with it, and the destructor does it if run() did not get there:
  /// an exception from a sink or on_cycle, between cycles, leaves a consistent field. One
  /// from inside a cycle (bad_alloc, a model's update) leaves x and w out of step, as
  /// any half-done cycle would.
  void finish() {
    if (finished_) return;
    for_each_chunk(ctx_, f_.size(), [&](std::size_t, index_t i0, index_t i1) { flush(i0, i1); });
    finished_ = true;
  }

  ~event_stepper() {
    if (!finished_) flush(0, f_.size());
  }

  event_stepper(const event_stepper&) = delete;
  event_stepper& operator=(const event_stepper&) = delete;

private:
  // How many wavefront neurons ahead the search prefetches: at the sizes where it
  // matters a wavefront's neighbours are scattered over as many rows as the wavefront
  // is long, and each is a cache miss.
  static constexpr std::size_t ahead = 8;
  // A neuron the search found, and its new activation.
  struct entry {
    J j;
    A x;
  };

  // What one block of the search found: per slot, the neurons and their new values,
  // ascending; and the neighbours it left to the serial pass.
  struct part {
    std::vector<std::vector<entry>> found;
    std::array<std::size_t, max_neighbours> count{};
    std::vector<index_t> left;
    std::vector<entry> sorted, spare; ///< the slots' entries merged, ascending, and scratch
    std::vector<J> merged;            ///< its neurons that turned active, ascending
    void resize(int n) { found.resize(static_cast<std::size_t>(n)); }
  };

  // One cycle in three passes:
  //   find     the neighbours of the last wavefront that are neither frozen nor found
  //            already (the thesis's list, Figure 3.3), one list per slot, and evaluate
  //            each as it is found. Nothing changes x during the search, so every neuron
  //            sees the activations of the cycle before, as in the sweep;
  //   settle   the new activations, and the neurons that turned active merged per
  //            block into one ascending list (settle), the blocks in parallel, most
  //            often each on the thread that searched it;
  //            then the seams' few neurons;
  //   join     the blocks' lists and the seams' into the wavefront, in order.
  template <int NN>
  const std::vector<index_t>& cycle_n() {
    const int n = NN > 0 ? NN : f_.connectivity();
    std::size_t blocks = 1;
    if (seeded_) {
      // The first cycle's neurons are listed already: evaluate them where they are.
      seeded_ = false;
      evaluate_first<NN>();
      for (int s = 1; s < n; ++s) parts_[0].count[static_cast<std::size_t>(s)] = 0;
      deferred_.clear();
    } else {
      blocks = find<NN>();
    }
    std::size_t found = deferred_.size();
    for (int s = 0; s < n; ++s)
      for (std::size_t b = 0; b < blocks; ++b)
        found += parts_[b].count[static_cast<std::size_t>(s)];
    evaluated_ = static_cast<index_t>(found);
    if (blocks > 1)
      ctx_.for_each_block(blocks, [&](std::size_t b) { settle(parts_[b], n); });
    else
      settle(parts_[0], n);
    // The seams, serially: few neurons.
    seam_.clear();
    for (const auto& [j, xn] : deferred_)
      if (apply_one(j, xn)) seam_.push_back(j);
    std::sort(seam_.begin(), seam_.end());
    // The wavefront in order: the seam before block b lies below block b's own stretch,
    // which lies below the seam after it (a periodic axis aside: then sorted).
    std::size_t total = seam_.size();
    for (std::size_t b = 0; b < blocks; ++b) total += parts_[b].merged.size();
    wave_.resize(total);
    index_t* o = wave_.data();
    auto q = seam_.begin();
    for (std::size_t b = 0; b < blocks; ++b) {
      const index_t own_from = blocks_.own_lo(b);
      for (; q != seam_.end() && *q < own_from; ++q) *o++ = *q;
      o = std::copy(parts_[b].merged.begin(), parts_[b].merged.end(), o);
    }
    std::copy(q, seam_.end(), o);
    if (wraps_ && !std::is_sorted(wave_.begin(), wave_.end()))
      std::sort(wave_.begin(), wave_.end());
    return wave_;
  }

  // Neuron j's inputs: read from the field only where its cell says they are non-zero.
  I alpha_of(index_t j, unsigned m) const { return (m & cell::alpha) ? alpha_[j] : I{}; }
  I beta_of(index_t j, unsigned m) const { return (m & cell::beta) ? beta_[j] : I{}; }

  // The activations of neuron i's n neighbours (cell m) into out, an absent one as A{}:
  // i + delta away from borders and wraps, the neighbourhood's own lookup on them.
  void neighbours_of(index_t i, unsigned m, int n, const A* x, std::span<index_t> c, A* out) const {
    if (!(m & cell::border)) {
      const index_t* d = f_.hood().deltas().data();
      for (int s = 0; s < n; ++s) out[s] = x[i + d[s]];
    } else {
      f_.grid_shape().coords(i, c);
      gather<A>(f_.grid_shape(), f_.hood(), f_.activation(), i, c, false, out);
    }
  }

  // One evaluation of neuron i against x (the activations of the cycle before): the
  // model's update (eq. 3.10, then 3.9 for SAPF) with w_i as its weight code gives it,
  // and the weights it leaves back into the code, or into the field where no code fits.
  template <int NN>
  A evaluate_one(index_t i, const A* x, std::uint8_t* cl, std::span<index_t> c) {
    const int n = NN > 0 ? NN : f_.connectivity();
    constexpr std::size_t slots = NN > 0 ? std::size_t{NN} : std::size_t{max_neighbours};
    const unsigned m = cl[i];
    std::array<A, slots> nx;
    neighbours_of(i, m, n, x, c, nx.data());
    // Only the n weights the update sees are zeroed: the array is max_neighbours long.
    std::array<W, slots> w;
    std::fill_n(w.data(), n, W{});
    const unsigned code = m >> cell::code_shift;
    if (code == cell::in_field) {
      if constexpr (field<M>::one_hot) {
        const int k = f_.connection(i);
        if (k > 0) w[static_cast<std::size_t>(k - 1)] = W{1};
      } else {
        std::copy_n(f_.weights_of(i), n, w.data());
      }
    } else if (code != 0) {
      w[code - 1] = W{1};
    }
    const A xn =
        M::update(x[i], w.data(), std::span<const A>(nx.data(), static_cast<std::size_t>(n)),
                  alpha_of(i, m), beta_of(i, m));
    unsigned next = 0, nonzero = 0;
    bool one = true;
    scan_weights(w.data(), n, next, nonzero, one);
    if constexpr (field<M>::one_hot) {
      if (nonzero > 1 || !one) throw_not_one_hot();
      // A connection past the code's reach lives in the field from now on.
      if (code == cell::in_field || next >= cell::in_field) {
        f_.set_connection(i, static_cast<int>(next));
        next = cell::in_field;
      }
    } else {
      if (code == cell::in_field || nonzero > 1 || !one || next >= cell::in_field) {
        std::copy_n(w.data(), n, f_.weights_of(i));
        next = cell::in_field;
      }
    }
    cl[i] = static_cast<std::uint8_t>((m & ~cell::code_mask) | (next << cell::code_shift));
    return xn;
  }

  // The weight codes of neurons [i0, i1) into the field (see finish).
  void flush(index_t i0, index_t i1) noexcept {
    if constexpr (field<M>::one_hot) {
      if (f_.connection_width() == 1)
        cell::flush_connections(cells_, f_.template connections<std::uint8_t>().data(), i0, i1);
      else
        cell::flush_connections(cells_, f_.template connections<std::uint16_t>().data(), i0, i1);
      return;
    } else {
      auto* w = f_.weights().data();
      with_connectivity(f_.connectivity(), [&](auto nn) {
        cell::flush_weights<decltype(nn)::value>(cells_, w, f_.connectivity(), i0, i1);
      });
    }
  }

  template <int NN>
  void evaluate_first() {
    auto& pt = parts_[0];
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f_.grid_shape().rank()));
    const A* x = f_.activation().data();
    std::uint8_t* cl = cells_;
    for (std::size_t r = 0; r < pt.count[0]; ++r) {
      entry& e = pt.found[0][r];
      cl[e.j] |= cell::seen;
      e.x = evaluate_one<NN>(e.j, x, cl, c);
    }
  }

  // The search, in blocks of the wavefront (block_partition.hpp): block b takes the
  // neighbours in its own stretch of the field, where no other block can find them, so
  // blocks share no neuron and need no locks; the few neighbours near the seams go to a
  // serial pass. Returns the number of blocks.
  template <int NN>
  std::size_t find() {
    blocks_.plan(wave_, parts_.size(), reach_);
    const std::size_t blocks = blocks_.blocks();
    const auto search = [&](std::size_t b) {
      find_block<NN>(b, blocks_.first(b), blocks_.last(b), blocks_.own_lo(b), blocks_.own_hi(b));
    };
    if (blocks == 1)
      search(0);
    else
      ctx_.for_each_block(blocks, search);
    // The seams, serially and in block order: claim and evaluate.
    deferred_.clear();
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f_.grid_shape().rank()));
    const A* x = f_.activation().data();
    std::uint8_t* cl = cells_;
    for (std::size_t b = 0; b < blocks; ++b)
      for (const index_t j : parts_[b].left) {
        if (cl[j] & (cell::frozen | cell::seen)) continue;
        cl[j] |= cell::seen;
        deferred_.push_back({j, evaluate_one<NN>(j, x, cl, c)});
      }
    return blocks;
  }

  // Wavefront neurons [r0, r1) into part b: the new neighbours in [lo, hi), each
  // evaluated; the others into part b's left list.
  template <int NN>
  void find_block(std::size_t b, std::size_t r0, std::size_t r1, index_t lo, index_t hi) {
    const shape& sh = f_.grid_shape();
    const neighbourhood& hood = f_.hood();
    const int n = NN > 0 ? NN : hood.size();
    constexpr std::size_t slots = NN > 0 ? std::size_t{NN} : std::size_t{max_neighbours};
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
    const index_t* d = hood.deltas().data();
    const index_t* wave = wave_.data();
    const A* x = f_.activation().data();
    std::uint8_t* cl = cells_;
    const bool pf = prefetch_;
    part& pt = parts_[b];
    pt.left.clear();
    // Each slot's list grows as it fills, not to the wavefront's length up front: at
    // high rank most slots find few neurons, and n lists as long as the wavefront would
    // be most of a 4-D run's memory (bench/README.md, "Bytes per neuron").
    std::array<entry*, slots> out{}, end{};
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      out[us] = pt.found[us].data();
      end[us] = out[us] + pt.found[us].size();
    }
    auto grow = [&](std::size_t us) {
      auto& v = pt.found[us];
      const auto used = static_cast<std::size_t>(out[us] - v.data());
      v.resize(std::max<std::size_t>(64, 2 * v.size()));
      out[us] = v.data() + used;
      end[us] = v.data() + v.size();
    };
    auto take = [&](index_t j, int s) {
      const auto us = static_cast<std::size_t>(s);
      if (j < lo || j >= hi) {
        pt.left.push_back(j);
        return;
      }
      const unsigned mj = cl[j];
      if (mj & (cell::frozen | cell::seen)) return;
      cl[j] = static_cast<std::uint8_t>(mj | cell::seen);
      if (out[us] == end[us]) grow(us);
      *out[us]++ = {static_cast<J>(j), evaluate_one<NN>(j, x, cl, c)};
    };
    for (std::size_t r = r0; r < r1; ++r) {
      if (pf && r + ahead < r1) {
        // What the neighbours of a wavefront neuron read: their cells, and the
        // activations up to two steps away.
        // Addresses formed as integers, unclamped: a prefetch never faults, and clamping
        // 2n addresses was a fifth of the search's instructions at rank 4.
        // One address a cache line: the neighbours one step along the last axis share
        // the line of the one in the middle (line_deltas_, a third of the slots).
        const index_t ia = wave[r + ahead];
        const auto cb = reinterpret_cast<std::uintptr_t>(cl);
        const auto xb = reinterpret_cast<std::uintptr_t>(x);
        for (const index_t dl : line_deltas_) {
          prefetch(reinterpret_cast<const void*>(cb + static_cast<std::uintptr_t>(ia + dl)));
          prefetch(reinterpret_cast<const void*>(xb + static_cast<std::uintptr_t>(ia + 2 * dl) *
                                                          sizeof(A)));
        }
      }
      const index_t i = wave[r];
      if (!(cl[i] & cell::border)) {
        for (int s = 0; s < n; ++s) take(i + d[s], s);
      } else {
        sh.coords(i, c);
        std::array<index_t, slots> js;
        hood.neighbours(sh, c, i, js.data());
        for (int s = 0; s < n; ++s)
          if (js[static_cast<std::size_t>(s)] >= 0) take(js[static_cast<std::size_t>(s)], s);
      }
    }
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      pt.count[us] = static_cast<std::size_t>(out[us] - pt.found[us].data());
    }
  }

  // New activation xn of neuron j into x and its marks; whether j turned active.
  bool apply_one(index_t j, A xn) {
    A* xs = f_.activation().data();
    const A xo = xs[j];
    xs[j] = xn;
    const unsigned mj = cells_[j] & ~cell::seen;
    cells_[j] = static_cast<std::uint8_t>(mj | (M::frozen(xn, alpha_of(j, mj)) ? cell::frozen : 0));
    return !M::is_active(xo) && M::is_active(xn);
  }

  // Part pt's new activations into x and the marks, and the neurons that turned active,
  // ascending, into pt.merged. The slots' entries are merged first, each with its value,
  // and applied in one ascending pass: fewer instructions than applying slot by slot and
  // merging the neurons that turned active after (bench/README.md). After a parallel
  // search each block does this to its own stretch of the field, still in the cache of
  // the core that searched it when TBB gives the block the same thread (most often);
  // blocks touch disjoint neurons, and their lists and their merge are their own.
  void settle(part& pt, int n) {
    std::array<const entry*, max_neighbours> lo{}, hi{};
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      entry* list = pt.found[us].data();
      // Within a slot the neighbour of i is i + delta (or absent at a border), ascending
      // in i like the wavefront, unless a periodic axis wraps.
      const auto by_index = [](const entry& a, const entry& b) { return a.j < b.j; };
      if (wraps_ && !std::is_sorted(list, list + pt.count[us], by_index))
        std::sort(list, list + pt.count[us], by_index);
      lo[us] = list;
      hi[us] = list + pt.count[us];
    }
    merge_lists(lo, hi, n, pt.sorted, pt.spare, [](const entry& e) { return e.j; });
    // Kept in place, without a branch: "turned active" is unpredictable.
    pt.merged.resize(pt.sorted.size());
    J* out = pt.merged.data();
    std::size_t k = 0;
    for (const entry& e : pt.sorted) {
      const bool turned = apply_one(e.j, e.x);
      out[k] = e.j;
      k += turned ? 1 : 0;
    }
    pt.merged.resize(k);
  }

  field<M>& f_;
  const execution_context& ctx_;
  byte_buffer cell_memory_;
  std::uint8_t* cells_ = nullptr; ///< N cells in cell_memory_
  const I* alpha_;
  const I* beta_;
  index_t active_ = 0;
  bool finished_ = false;
  std::vector<part> parts_;
  std::vector<std::pair<index_t, A>> deferred_; ///< the seams' neurons, evaluated
  block_partition blocks_;                      ///< the last search's blocks
  std::vector<index_t> seam_;                   ///< the seams' neurons that turned active
  std::vector<index_t> wave_;
  std::vector<index_t> injected_, spare_wave_; ///< inject()'s halo neurons, and scratch
  index_t evaluated_ = 0;
  index_t reach_ = 0;                ///< the largest |delta|: how far a neighbour lies in index
  std::vector<index_t> line_deltas_; ///< what the search prefetches (find_block)
  bool seeded_ = false;
  bool prefetch_ = false;
  bool wraps_ = false; ///< a periodic axis: slot lists may be out of order
};

} // namespace wenn::detail

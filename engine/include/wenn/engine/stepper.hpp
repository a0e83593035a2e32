#pragma once
// The two steppers of one field. Both call the model's update for one neuron with the
// activations of the cycle before (double buffering), so the field after each cycle does
// not depend on evaluation order or thread count:
//   sweep  evaluates every neuron in every cycle, in parallel: O(N x C), the literal
//          neural-network emulation of section 3.3;
//   event  evaluates only the neurons next to the last wavefront (the thesis's list
//          emulation, Figure 3.3): O(N).
// A run starts from the field's current state and goes until equilibrium (the first
// cycle in which no neuron turns active), a cycle budget, or cancellation.
#include "wenn/engine/buffer.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/recorder.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace wenn {

enum class stepper_mode { sweep, event };

/// Which code evaluates the interior of the field in a sweep: the model's run kernel
/// when it has one and says it fits (automatic), or the scalar update everywhere.
/// Both must give the same field; the choice exists so tests can compare them.
enum class kernel_choice { automatic, scalar };

inline std::string_view to_string(stepper_mode m) {
  return m == stepper_mode::sweep ? "sweep" : "event";
}

/// The inverse of to_string; nothing for any other text.
inline std::optional<stepper_mode> parse_stepper_mode(std::string_view text) {
  if (text == "sweep") return stepper_mode::sweep;
  if (text == "event") return stepper_mode::event;
  return std::nullopt;
}

/// After every cycle that produced a wavefront.
struct cycle_report {
  index_t wavefronts = 0;     ///< wavefronts so far (the last one is wavefronts - 1)
  index_t wavefront_size = 0; ///< neurons in the last wavefront
  index_t active = 0;         ///< active neurons so far
};

struct run_options {
  stepper_mode mode = stepper_mode::sweep;
  /// Stop after this many cycles even if the field still changes; < 0: no budget.
  index_t max_cycles = -1;
  /// Receives every wavefront; may be null.
  wavefront_sink* sink = nullptr;
  /// Sweep only: see kernel_choice.
  kernel_choice kernel = kernel_choice::automatic;
  /// Called after each cycle that produced a wavefront; returning false cancels the run.
  std::function<bool(const cycle_report&)> on_cycle;
};

enum class run_status { equilibrium, cycle_budget, cancelled };

inline std::string_view to_string(run_status s) {
  switch (s) {
  case run_status::equilibrium:
    return "equilibrium";
  case run_status::cycle_budget:
    return "cycle budget";
  case run_status::cancelled:
    return "cancelled";
  }
  return "?";
}

struct run_result {
  run_status status = run_status::equilibrium;
  index_t wavefronts = 0;     ///< C, the number of wavefronts
  index_t cycles_run = 0;     ///< cycles evaluated, the equilibrium cycle included
  index_t neuron_updates = 0; ///< model updates evaluated
  index_t active = 0;         ///< active neurons at the end
};

namespace detail {

/// Neighbour activations of neuron i at coords c, read from x (absent = resting).
template <class A>
inline void gather(const shape& sh, const neighbourhood& hood, std::span<const A> x, index_t i,
                   std::span<const index_t> c, bool interior, A* out) {
  const int n = hood.size();
  const auto d = hood.deltas();
  if (interior) {
    for (int s = 0; s < n; ++s)
      out[s] = x[static_cast<std::size_t>(i + d[static_cast<std::size_t>(s)])];
  } else {
    for (int s = 0; s < n; ++s) {
      const index_t j = hood.neighbour(sh, c, s);
      out[s] = j < 0 ? A{} : x[static_cast<std::size_t>(j)];
    }
  }
}

/// Whether every axis but the last keeps coords c away from the border.
inline bool outer_interior(const shape& sh, std::span<const index_t> c) {
  for (int a = 0; a + 1 < sh.rank(); ++a)
    if (c[static_cast<std::size_t>(a)] < 1 || c[static_cast<std::size_t>(a)] > sh.dim(a) - 2)
      return false;
  return true;
}

inline constexpr int max_rank = 16;

/// The passes over every neuron that a run makes besides its cycles go in chunks of
/// 2^20 neurons, in parallel: chunks_of(n) of them.
inline constexpr index_t chunk_neurons = index_t{1} << 20;
inline std::size_t chunks_of(index_t n) {
  return static_cast<std::size_t>((n + chunk_neurons - 1) / chunk_neurons);
}

/// body(b, i0, i1) for chunk b = [i0, i1) of [0, n), b in [0, chunks_of(n)), in parallel.
template <class Body>
void for_each_chunk(const execution_context& ctx, index_t n, Body&& body) {
  ctx.for_each_block(chunks_of(n), [&](std::size_t b) {
    const index_t i0 = static_cast<index_t>(b) * chunk_neurons;
    body(b, i0, std::min(n, i0 + chunk_neurons));
  });
}

} // namespace detail

/// Runs the field f until a termination condition; see the file comment.
template <neuron_model M>
run_result run(field<M>& f, const execution_context& ctx, const run_options& opt);

// ---------------------------------------------------------------------------------------

namespace detail {

/// One neuron through the model's scalar update; its weights are updated in place.
template <neuron_model M>
inline typename M::activation_type update_one(field<M>& f,
                                              std::span<const typename M::activation_type> x,
                                              index_t i, const typename M::activation_type* nx) {
  const auto ui = static_cast<std::size_t>(i);
  return M::update(
      x[ui], f.weights_of(i),
      std::span<const typename M::activation_type>(nx, static_cast<std::size_t>(f.connectivity())),
      f.inhibitory()[ui], f.excitatory()[ui]);
}

template <neuron_model M>
class sweep_stepper {
public:
  using A = typename M::activation_type;
  using W = typename M::weight_type;

  sweep_stepper(field<M>& f, const execution_context& ctx, kernel_choice kernel)
      : f_(f), ctx_(ctx) {
    next_.resize(static_cast<std::size_t>(f.size()));
    // A few blocks per thread balance the borders' slower path; the split does not
    // change the result, only who computes it.
    const index_t target = std::max<index_t>(4096, f.size() / (ctx.threads() * 8));
    blocks_ = static_cast<std::size_t>(std::max<index_t>(1, (f.size() + target - 1) / target));
    block_len_ = (f.size() + static_cast<index_t>(blocks_) - 1) / static_cast<index_t>(blocks_);
    found_.resize(blocks_);
    if constexpr (run_kernel_model<M>)
      use_kernel_ =
          kernel == kernel_choice::automatic && M::run_kernel_fits(f.connectivity(), f.size());
  }

  /// One cycle; returns the neurons that turned active, ascending.
  const std::vector<index_t>& cycle() {
    const shape& sh = f_.geometry();
    const neighbourhood& hood = f_.hood();
    const std::span<const A> x = f_.activation();
    const int last = sh.rank() - 1;
    const index_t len = sh.dim(last);

    ctx_.for_each_block(blocks_, [&](std::size_t b) {
      const index_t i0 = static_cast<index_t>(b) * block_len_;
      const index_t i1 = std::min(f_.size(), i0 + block_len_);
      auto& found = found_[b];
      found.clear();
      std::array<index_t, max_rank> cbuf{};
      const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
      std::array<A, max_neighbours> nx{};
      if (i0 >= i1) return;
      sh.coords(i0, c);
      bool outer = outer_interior(sh, c);
      for (index_t i = i0; i < i1;) {
        const index_t p = c[static_cast<std::size_t>(last)];
        const bool interior = outer && p >= 1 && p <= len - 2;
        if (interior && use_kernel_) {
          // The interior of a row in one call of the model's run kernel.
          const index_t run_len = std::min(i1 - i, len - 1 - p);
          if constexpr (run_kernel_model<M>)
            M::update_run(x.data(), next_.data(), f_.weights().data(), hood.deltas().data(),
                          hood.size(), f_.inhibitory().data(), f_.excitatory().data(), i, run_len);
          // Newly active neurons, appended without a branch: a random field makes
          // "turned active" unpredictable, and locals keep the loop free of reloads.
          const std::size_t at = found.size();
          found.resize(at + static_cast<std::size_t>(run_len));
          index_t* out = found.data() + at;
          const A* xo = x.data();
          const A* xn = next_.data();
          std::size_t k = 0;
          for (index_t q = i; q < i + run_len; ++q) {
            out[k] = q;
            k += static_cast<std::size_t>(int{!M::is_active(xo[q])} & int{M::is_active(xn[q])});
          }
          found.resize(at + k);
          i += run_len;
          c[static_cast<std::size_t>(last)] += run_len; // stays <= len - 2: no carry
          continue;
        }
        gather<A>(sh, hood, x, i, c, interior, nx.data());
        const A xo = x[static_cast<std::size_t>(i)];
        const A xn = update_one<M>(f_, x, i, nx.data());
        next_[static_cast<std::size_t>(i)] = xn;
        if (!M::is_active(xo) && M::is_active(xn)) found.push_back(i);
        ++i;
        // Step the coordinates to i (C order).
        int a = last;
        while (a >= 0 && ++c[static_cast<std::size_t>(a)] == sh.dim(a))
          c[static_cast<std::size_t>(a--)] = 0;
        if (a < last) outer = outer_interior(sh, c);
      }
    });
    f_.swap_activation(next_);
    wave_.clear();
    for (const auto& fb : found_) wave_.insert(wave_.end(), fb.begin(), fb.end());
    return wave_;
  }

  index_t updates_per_cycle() const { return f_.size(); }

private:
  field<M>& f_;
  const execution_context& ctx_;
  field_array<A> next_;
  std::size_t blocks_ = 1;
  index_t block_len_ = 0;
  std::vector<std::vector<index_t>> found_;
  std::vector<index_t> wave_;
  bool use_kernel_ = false;
};

/// Hints the cache that p will be read soon (a no-op where the compiler has no builtin).
inline void prefetch(const void* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

/// Merges the sorted ranges [a, ae) and [b, be) into out without a data-dependent
/// branch: candidate lists interleave unpredictably, and a mispredicted branch per
/// element costs more than the two selects.
inline index_t* merge_branchless(const index_t* a, const index_t* ae, const index_t* b,
                                 const index_t* be, index_t* out) {
  while (a < ae && b < be) {
    const index_t va = *a, vb = *b;
    const bool take_b = vb < va;
    *out++ = take_b ? vb : va;
    a += !take_b;
    b += take_b;
  }
  out = std::copy(a, ae, out);
  return std::copy(b, be, out);
}

template <wavefront_local_model M>
class event_stepper {
public:
  using A = typename M::activation_type;
  using W = typename M::weight_type;
  using I = typename M::input_type;

  event_stepper(field<M>& f, const execution_context& ctx)
      : f_(f), ctx_(ctx), alpha_(f.inhibitory().data()), beta_(f.excitatory().data()) {
    const index_t N = f.size();
    const A* x = f.activation().data();
    const I* alpha = alpha_;
    const I* beta = beta_;
    const W* w = f.weights().data();
    const int n = f.connectivity();
    // One byte per neuron holds all the stepper asks of a neuron besides x: the marks
    // (frozen, by M::frozen, kept up to date as neurons change; "found already this
    // cycle"; "on a border or a wrap", its neighbours not i + delta, precomputed so that
    // no neuron needs a division), whether each input is non-zero (the values are read
    // only then: at the goal, or on an obstacle that is not frozen), and the neuron's
    // weights while the run changes them (weight codes, below). At large N every array
    // a neuron reads is one more cache miss, and the wavefront's working set decides
    // whether the last cycle's lines are still cached: one byte here against 4 of w and
    // 3 of the earlier cell took the search from 11 to 5 bytes a neuron, the BFS's 5.
    // On huge pages (byte_buffer): faulting in small pages was a sixth of a 1.6e7-neuron
    // run here. The loop below writes every cell.
    cell_memory_ = byte_buffer(static_cast<std::size_t>(N));
    cells_ = reinterpret_cast<std::uint8_t*>(cell_memory_.data());
    std::uint8_t* cl = cells_;
    parts_.resize(static_cast<std::size_t>(std::max(1, ctx.threads())));
    for (auto& pt : parts_) pt.resize(n);
    // First cycle: only inactive neurons that are excited or next to an active one can
    // change (wavefront_local_model: in a fresh field, the excited ones); they go to
    // part 0, slot 0, ascending. In parallel blocks: at 1.6e7 neurons this pass, the
    // first touch of the cells' pages, is a tenth of a whole run.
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
        const W* __restrict wr = w;
        std::uint8_t* __restrict cr = cl;
        index_t act = 0;
        for (index_t i = i0; i < i1; ++i) {
          act += M::is_active(xr[i]) ? 1 : 0;
          cr[i] = static_cast<std::uint8_t>((M::frozen(xr[i], ar[i]) ? frozen_mark : 0) |
                                            (ar[i] != I{} ? alpha_mark : 0) |
                                            (br[i] != I{} ? beta_mark : 0));
        }
        actives[b] = act;
        // All weights 0 in the chunk, as in a fresh field, is one more such loop.
        for (index_t k = i0 * n; k < i1 * n; ++k) weighted |= wr[k] != W{} ? 1u : 0u;
      }
      // Frozen neurons are never evaluated, and their weights stay as they are.
      if (weighted != 0)
        for (index_t i = i0; i < i1; ++i)
          if (!(cl[i] & frozen_mark) &&
              !std::all_of(w + i * n, w + (i + 1) * n, [](W v) { return v == W{}; }))
            cl[i] = static_cast<std::uint8_t>(cl[i] | in_field << code_shift);
      for (index_t i = i0; i < i1; ++i)
        if ((cl[i] & (beta_mark | frozen_mark)) == beta_mark) first_lists[b].push_back(i);
    });
    for (const index_t a : actives) active_ += a;
    mark_borders();
    if (active_ > 0) {
      for_each_chunk(ctx, N, [&](std::size_t b, index_t i0, index_t i1) {
        std::array<index_t, max_rank> cbuf{};
        const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f.geometry().rank()));
        std::array<A, max_neighbours> nx{};
        first_lists[b].clear(); // the excited ones again, in order with the others
        for (index_t i = i0; i < i1; ++i) {
          const unsigned m = cl[i];
          if (m & frozen_mark) continue;
          neighbours_of(i, m, n, x, c, nx.data());
          bool next_to_active = false;
          for (int s = 0; s < n; ++s)
            next_to_active |= M::is_active(nx[static_cast<std::size_t>(s)]);
          if (next_to_active || (m & beta_mark)) first_lists[b].push_back(i);
        }
      });
    }
    auto& first = parts_[0].list[0];
    for (const auto& e : first_lists) first.insert(first.end(), e.begin(), e.end());
    parts_[0].value[0].resize(first.size());
    parts_[0].count[0] = first.size();
    seeded_ = true;
    for (const index_t d : f.hood().deltas()) reach_ = std::max(reach_, d < 0 ? -d : d);
    // Prefetching pays only once the state no longer fits the caches (about 11 bytes a
    // neuron with the field against 1 MiB of L2 here); below that it is pure overhead.
    prefetch_ = N >= (index_t{1} << 18);
    for (int a = 0; a < f.geometry().rank(); ++a) wraps_ = wraps_ || f.geometry().periodic(a);
  }

  const std::vector<index_t>& cycle() {
    if (finished_) throw logic_error("event_stepper::cycle after finish");
    // n known at compile time for the usual neighbourhoods: the model's loops unroll.
    switch (f_.connectivity()) {
    case 4:
      return cycle_n<4>();
    case 6:
      return cycle_n<6>();
    case 8:
      return cycle_n<8>();
    default:
      return cycle_n<0>();
    }
  }

  index_t updates_per_cycle() const { return evaluated_; }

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
  static constexpr unsigned frozen_mark = 1, seen_mark = 2, border_mark = 4, alpha_mark = 8,
                            beta_mark = 16;
  // Weight codes, the top three bits of a cell. A run changes the weights of the
  // neurons it evaluates, and in the SAPF model eq. 3.10 makes exactly one of them 1
  // where all were 0: the code keeps that in the cell, and w is written once, in
  // order, when the run ends (finish), instead of a cache miss per neuron mid-run.
  //   0           all weights 0, in the field as well (or a frozen neuron, never
  //               evaluated, whose weights the field holds);
  //   1 .. 6      weight code - 1 is 1 and the others 0; the field still holds zeros;
  //   in_field    anything else: the field holds the weights, read and written there.
  static constexpr unsigned code_shift = 5, in_field = 7;
  static constexpr unsigned code_mask = in_field << code_shift;
  // How many wavefront neurons ahead the search prefetches: at the sizes where it
  // matters a wavefront's neighbours are scattered over as many rows as the wavefront
  // is long, and each is a cache miss.
  static constexpr std::size_t ahead = 8;
  // Wavefronts shorter than this are searched by one thread: a parallel region costs
  // a few microseconds, about a thousand neurons' worth.
  static constexpr std::size_t parallel_from = 768;

  // What one block of the search found: per slot, the neurons and their new values,
  // ascending; and the neighbours it left to the serial pass.
  struct part {
    std::vector<std::vector<index_t>> list;
    std::vector<std::vector<A>> value;
    std::array<std::size_t, max_neighbours> count{};
    std::vector<index_t> left;
    std::vector<index_t> merged, spare; ///< its neurons that turned active, ascending
    void resize(int n) {
      list.resize(static_cast<std::size_t>(n));
      value.resize(static_cast<std::size_t>(n));
    }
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
      const index_t own_from = b == 0 ? std::numeric_limits<index_t>::min() : bounds_[b] + reach_;
      for (; q != seam_.end() && *q < own_from; ++q) *o++ = *q;
      o = std::copy(parts_[b].merged.begin(), parts_[b].merged.end(), o);
    }
    std::copy(q, seam_.end(), o);
    if (wraps_ && !std::is_sorted(wave_.begin(), wave_.end()))
      std::sort(wave_.begin(), wave_.end());
    return wave_;
  }

  // Sets border_mark on every neuron whose coordinates are not neighbourhood::interior:
  // the first and last index of each axis, walked as slabs so that no division is needed.
  void mark_borders() {
    const shape& sh = f_.geometry();
    for (int a = 0; a < sh.rank(); ++a) {
      const index_t stride = sh.stride(a), dim = sh.dim(a);
      const index_t outer = sh.size() / (stride * dim); // slabs before axis a
      for (index_t o = 0; o < outer; ++o)
        for (const index_t c : {index_t{0}, dim - 1}) {
          const index_t base = (o * dim + c) * stride;
          for (index_t i = base; i < base + stride; ++i) cells_[i] |= border_mark;
        }
    }
  }

  // i + delta clamped into the field: a prefetch address that is always valid.
  index_t clamp(index_t j) const { return std::min(std::max(j, index_t{0}), f_.size() - 1); }

  // Neuron j's inputs: read from the field only where its cell says they are non-zero.
  I alpha_of(index_t j, unsigned m) const { return (m & alpha_mark) ? alpha_[j] : I{}; }
  I beta_of(index_t j, unsigned m) const { return (m & beta_mark) ? beta_[j] : I{}; }

  // The activations of neuron i's n neighbours (cell m) into out, an absent one as A{}:
  // i + delta away from borders and wraps, the neighbourhood's own lookup on them.
  void neighbours_of(index_t i, unsigned m, int n, const A* x, std::span<index_t> c, A* out) const {
    if (!(m & border_mark)) {
      const index_t* d = f_.hood().deltas().data();
      for (int s = 0; s < n; ++s) out[s] = x[i + d[s]];
    } else {
      f_.geometry().coords(i, c);
      gather<A>(f_.geometry(), f_.hood(), f_.activation(), i, c, false, out);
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
    W* wf = f_.weights().data() + i * n;
    std::array<W, slots> w{};
    const unsigned code = m >> code_shift;
    if (code == in_field)
      std::copy_n(wf, n, w.data());
    else if (code != 0)
      w[code - 1] = W{1};
    const A xn =
        M::update(x[i], w.data(), std::span<const A>(nx.data(), static_cast<std::size_t>(n)),
                  alpha_of(i, m), beta_of(i, m));
    unsigned next = 0, nonzero = 0;
    bool one = true;
    for (int s = 0; s < n; ++s) {
      const W v = w[static_cast<std::size_t>(s)];
      if (v == W{}) continue;
      ++nonzero;
      one = v == W{1};
      next = static_cast<unsigned>(s) + 1;
    }
    if (code == in_field || nonzero > 1 || !one || next >= in_field) {
      std::copy_n(w.data(), n, wf);
      next = in_field;
    }
    cl[i] = static_cast<std::uint8_t>((m & ~code_mask) | (next << code_shift));
    return xn;
  }

  // The weight codes of neurons [i0, i1) into the field (see finish).
  void flush(index_t i0, index_t i1) noexcept {
    switch (f_.connectivity()) {
    case 4:
      return flush_n<4>(i0, i1);
    case 6:
      return flush_n<6>(i0, i1);
    case 8:
      return flush_n<8>(i0, i1);
    default:
      return flush_n<0>(i0, i1);
    }
  }

  // Every weight of [i0, i1) rewritten, without a branch: with n known, the compiler
  // vectorises this; codes are unpredictable where obstacles are random.
  template <int NN>
  void flush_n(index_t i0, index_t i1) noexcept {
    const index_t n = NN > 0 ? NN : f_.connectivity();
    W* w = f_.weights().data();
    if constexpr ((NN == 4 || NN == 8) && sizeof(W) == 1 &&
                  std::endian::native == std::endian::little) {
      // A neuron's weights as one word, rewritten whole where it has a one-hot code (its
      // weights in the field are all 0 then), as it was elsewhere: a loop without
      // branches the compiler vectorises. Byte s of the word is slot s.
      using word = std::conditional_t<NN == 4, std::uint32_t, std::uint64_t>;
      const std::uint8_t* __restrict cr = cells_;
      std::byte* __restrict wb = reinterpret_cast<std::byte*>(w);
      for (index_t i = i0; i < i1; ++i) {
        const unsigned code = cr[i] >> code_shift;
        const bool one_hot = code - 1u < in_field - 1u; // 1 .. in_field - 1
        word v;
        std::memcpy(&v, wb + i * NN, sizeof v);
        // (The modulo only keeps the shift defined where the code is not one-hot.)
        v = one_hot ? word{1} << (8 * (code - 1) % (8 * sizeof(word))) : v;
        std::memcpy(wb + i * NN, &v, sizeof v);
      }
      return;
    }
    for (index_t i = i0; i < i1; ++i) {
      const unsigned code = cells_[i] >> code_shift;
      const bool one_hot = code - 1u < in_field - 1u; // 1 .. in_field - 1
      const index_t slot = static_cast<index_t>(code) - 1;
      if (one_hot) w[i * n + slot] = W{1};
    }
  }

  template <int NN>
  void evaluate_first() {
    auto& pt = parts_[0];
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f_.geometry().rank()));
    const A* x = f_.activation().data();
    std::uint8_t* cl = cells_;
    for (std::size_t r = 0; r < pt.count[0]; ++r) {
      const index_t i = pt.list[0][r];
      cl[i] |= seen_mark;
      pt.value[0][r] = evaluate_one<NN>(i, x, cl, c);
    }
  }

  // The search, in blocks of the wavefront. Block b takes the neighbours in its own
  // stretch of the field, [bounds_[b] + reach, bounds_[b + 1] - reach), where no other
  // block can find them, so blocks share no neuron and need no locks; the few
  // neighbours near the seams go to a serial pass. Returns the number of blocks.
  template <int NN>
  std::size_t find() {
    const std::size_t m = wave_.size();
    std::size_t blocks = 1;
    if (m >= parallel_from && parts_.size() > 1)
      blocks = std::min(parts_.size(), m / (parallel_from / 2));
    // A block's own stretch is its wavefront's span less reach at each end: where spans
    // are short against reach (3-D, K >= 2), most neurons would go to the serial seams.
    while (blocks > 1 && (wave_.back() - wave_.front()) / static_cast<index_t>(blocks) < 8 * reach_)
      --blocks;
    bounds_.resize(blocks + 1);
    starts_.resize(blocks + 1);
    const index_t lowest = std::numeric_limits<index_t>::min() / 2;
    const index_t highest = std::numeric_limits<index_t>::max() / 2;
    for (std::size_t b = 0; b <= blocks; ++b) {
      starts_[b] = b * m / blocks;
      bounds_[b] = b == 0 ? lowest : (b == blocks ? highest : wave_[starts_[b]]);
    }
    if (blocks == 1) {
      find_block<NN>(0, 0, m, lowest, highest);
    } else {
      ctx_.for_each_block(blocks, [&](std::size_t b) {
        find_block<NN>(b, starts_[b], starts_[b + 1], b == 0 ? lowest : bounds_[b] + reach_,
                       b + 1 == blocks ? highest : bounds_[b + 1] - reach_);
      });
    }
    // The seams, serially and in block order: claim and evaluate.
    deferred_.clear();
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f_.geometry().rank()));
    const A* x = f_.activation().data();
    std::uint8_t* cl = cells_;
    for (std::size_t b = 0; b < blocks; ++b)
      for (const index_t j : parts_[b].left) {
        if (cl[j] & (frozen_mark | seen_mark)) continue;
        cl[j] |= seen_mark;
        deferred_.push_back({j, evaluate_one<NN>(j, x, cl, c)});
      }
    return blocks;
  }

  // Wavefront neurons [r0, r1) into part b: the new neighbours in [lo, hi), each
  // evaluated; the others into part b's left list.
  template <int NN>
  void find_block(std::size_t b, std::size_t r0, std::size_t r1, index_t lo, index_t hi) {
    const shape& sh = f_.geometry();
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
    std::array<index_t*, slots> out{};
    std::array<A*, slots> val{};
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      if (pt.list[us].size() < r1 - r0) {
        pt.list[us].resize(r1 - r0);
        pt.value[us].resize(r1 - r0);
      }
      out[us] = pt.list[us].data();
      val[us] = pt.value[us].data();
    }
    auto take = [&](index_t j, int s) {
      const auto us = static_cast<std::size_t>(s);
      if (j < lo || j >= hi) {
        pt.left.push_back(j);
        return;
      }
      const unsigned mj = cl[j];
      if (mj & (frozen_mark | seen_mark)) return;
      cl[j] = static_cast<std::uint8_t>(mj | seen_mark);
      *val[us]++ = evaluate_one<NN>(j, x, cl, c);
      *out[us]++ = j;
    };
    for (std::size_t r = r0; r < r1; ++r) {
      if (pf && r + ahead < r1) {
        // What the neighbours of a wavefront neuron read: their cells, and the
        // activations up to two steps away.
        const index_t ia = wave[r + ahead];
        for (int s = 0; s < n; ++s) {
          prefetch(cl + clamp(ia + d[s]));
          prefetch(x + clamp(ia + 2 * d[s]));
        }
      }
      const index_t i = wave[r];
      if (!(cl[i] & border_mark)) {
        for (int s = 0; s < n; ++s) take(i + d[s], s);
      } else {
        sh.coords(i, c);
        std::array<index_t, slots> js;
        for (int s = 0; s < n; ++s) js[static_cast<std::size_t>(s)] = hood.neighbour(sh, c, s);
        for (int s = 0; s < n; ++s)
          if (js[static_cast<std::size_t>(s)] >= 0) take(js[static_cast<std::size_t>(s)], s);
      }
    }
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      pt.count[us] = static_cast<std::size_t>(out[us] - pt.list[us].data());
    }
  }

  // New activation xn of neuron j into x and its marks; whether j turned active.
  bool apply_one(index_t j, A xn) {
    A* xs = f_.activation().data();
    const A xo = xs[j];
    xs[j] = xn;
    const unsigned mj = cells_[j] & ~seen_mark;
    cells_[j] = static_cast<std::uint8_t>(mj | (M::frozen(xn, alpha_of(j, mj)) ? frozen_mark : 0));
    return !M::is_active(xo) && M::is_active(xn);
  }

  // Part pt's new activations into x and the marks, and the neurons that turned active
  // merged, ascending, into pt.merged. After a parallel search each block does this to
  // its own stretch of the field, still in the cache of the core that searched it when
  // TBB gives the block the same thread (most often); blocks touch disjoint neurons, and
  // their lists and their merge are their own.
  void settle(part& pt, int n) {
    std::array<const index_t*, max_neighbours> lo{}, hi{};
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      index_t* list = pt.list[us].data();
      const A* xv = pt.value[us].data();
      // Kept in place, without a branch: "turned active" is unpredictable.
      std::size_t k = 0;
      for (std::size_t r = 0; r < pt.count[us]; ++r) {
        const index_t j = list[r];
        const bool turned = apply_one(j, xv[r]);
        list[k] = j;
        k += turned ? 1 : 0;
      }
      // Within a slot the neighbour of i is i + delta (or absent at a border), ascending
      // in i like the wavefront, unless a periodic axis wraps.
      if (wraps_ && !std::is_sorted(list, list + k)) std::sort(list, list + k);
      lo[us] = list;
      hi[us] = list + k;
    }
    merge_lists(lo, hi, n, pt.merged, pt.spare);
  }

  // The sorted, disjoint ranges [lo[s], hi[s]), s < n, merged into out (resized),
  // pairwise: each element takes part in log2(n) merges. spare: scratch.
  static void merge_lists(std::array<const index_t*, max_neighbours> lo,
                          std::array<const index_t*, max_neighbours> hi, int n,
                          std::vector<index_t>& out, std::vector<index_t>& spare) {
    std::size_t total = 0;
    for (int s = 0; s < n; ++s)
      total += static_cast<std::size_t>(hi[static_cast<std::size_t>(s)] -
                                        lo[static_cast<std::size_t>(s)]);
    out.resize(total);
    if (n == 1) {
      std::copy(lo[0], hi[0], out.begin());
      return;
    }
    if (spare.size() < total) spare.resize(total);
    // Levels alternate between out and spare, arranged so that the last writes out.
    int levels = 0;
    for (int k = n; k > 1; k = (k + 1) / 2) ++levels;
    index_t* bufs[2] = {out.data(), spare.data()};
    int target = (levels % 2 == 1) ? 0 : 1;
    int k = n;
    while (k > 1) {
      const int pairs = (k + 1) / 2;
      index_t* o = bufs[target];
      for (int r = 0; r < pairs; ++r) {
        const auto us = static_cast<std::size_t>(2 * r);
        index_t* at = o;
        if (2 * r + 1 < k)
          o = merge_branchless(lo[us], hi[us], lo[us + 1], hi[us + 1], o);
        else
          o = std::copy(lo[us], hi[us], o);
        lo[static_cast<std::size_t>(r)] = at;
        hi[static_cast<std::size_t>(r)] = o;
      }
      k = pairs;
      target ^= 1;
    }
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
  std::vector<index_t> bounds_;     ///< per block: the index its wavefront stretch starts at
  std::vector<std::size_t> starts_; ///< per block: its first wavefront position
  std::vector<index_t> seam_;       ///< the seams' neurons that turned active
  std::vector<index_t> wave_;
  index_t evaluated_ = 0;
  index_t reach_ = 0; ///< the largest |delta|: how far a neighbour lies in index
  bool seeded_ = false;
  bool prefetch_ = false;
  bool wraps_ = false; ///< a periodic axis: slot lists may be out of order
};

template <class S>
run_result drive(S& stepper, index_t active_before, const run_options& opt) {
  run_result r;
  r.active = active_before;
  r.status = run_status::equilibrium;
  while (true) {
    if (opt.max_cycles >= 0 && r.cycles_run >= opt.max_cycles) {
      r.status = run_status::cycle_budget;
      break;
    }
    const auto& wave = stepper.cycle();
    ++r.cycles_run;
    r.neuron_updates += stepper.updates_per_cycle();
    if (wave.empty()) break; // equilibrium: the first cycle with no new activation
    ++r.wavefronts;
    r.active += static_cast<index_t>(wave.size());
    if (opt.sink) opt.sink->on_wavefront(wave);
    if (opt.on_cycle &&
        !opt.on_cycle({r.wavefronts, static_cast<index_t>(wave.size()), r.active})) {
      r.status = run_status::cancelled;
      break;
    }
  }
  return r;
}

} // namespace detail

template <neuron_model M>
run_result run(field<M>& f, const execution_context& ctx, const run_options& opt) {
  if (f.geometry().rank() > detail::max_rank)
    throw input_error("fields of more than 16 dimensions are not supported");
  if (opt.mode == stepper_mode::sweep) {
    // Active neurons before the run, counted in parallel blocks: a pass over all of x.
    std::vector<index_t> counts(detail::chunks_of(f.size()), 0);
    const auto x = f.activation();
    detail::for_each_chunk(ctx, f.size(), [&](std::size_t b, index_t i0, index_t i1) {
      index_t c = 0;
      for (index_t i = i0; i < i1; ++i) c += M::is_active(x[static_cast<std::size_t>(i)]) ? 1 : 0;
      counts[b] = c;
    });
    index_t active = 0;
    for (const index_t c : counts) active += c;
    detail::sweep_stepper<M> s(f, ctx, opt.kernel);
    return detail::drive(s, active, opt);
  }
  if constexpr (wavefront_local_model<M>) {
    // The stepper's own first pass over the field counts the active neurons.
    detail::event_stepper<M> s(f, ctx);
    const run_result r = detail::drive(s, s.active_at_start(), opt);
    s.finish();
    return r;
  } else {
    throw input_error("the event stepper needs a wavefront-local neuron model");
  }
}

} // namespace wenn

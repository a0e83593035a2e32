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

  event_stepper(field<M>& f, const execution_context& ctx) : f_(f), ctx_(ctx) {
    const index_t N = f.size();
    const A* x = f.activation().data();
    const I* alpha = f.inhibitory().data();
    const I* beta = f.excitatory().data();
    const int n = f.connectivity();
    // One cell per neuron holds all the stepper asks of a neuron besides x and w: the
    // marks (frozen, by M::frozen, kept up to date as neurons change; "found already
    // this cycle"; "on a border or a wrap", its neighbours not i + delta, precomputed so
    // that no neuron needs a division) and a copy of its two inputs, which a run never
    // changes. One array instead of three: at large N each array a neuron reads is one
    // more cache miss. On huge pages (byte_buffer): faulting in 3 B/neuron of small pages
    // was a sixth of a 1.6e7-neuron run here. The loop below writes every cell.
    cell_memory_ = byte_buffer(static_cast<std::size_t>(N) * sizeof(cell));
    cells_ = std::uninitialized_default_construct_n(reinterpret_cast<cell*>(cell_memory_.data()),
                                                    static_cast<std::size_t>(N)) -
             static_cast<std::size_t>(N);
    cell* cl = cells_;
    parts_.resize(static_cast<std::size_t>(std::max(1, ctx.threads())));
    for (auto& pt : parts_) pt.resize(n);
    deferred_.resize(static_cast<std::size_t>(n));
    lists_.resize(static_cast<std::size_t>(n));
    // First cycle: only excited inactive neurons can change (wavefront_local_model);
    // they go to part 0, slot 0, ascending. In parallel blocks: at 1.6e7 neurons this
    // pass, the first touch of the cells' pages, is a tenth of a whole run.
    std::vector<std::vector<index_t>> excited(chunks_of(N));
    for_each_chunk(ctx, N, [&](std::size_t b, index_t i0, index_t i1) {
      for (index_t i = i0; i < i1; ++i) {
        const bool frozen = M::frozen(x[i], alpha[i]);
        cl[i] = {static_cast<std::uint8_t>(frozen ? frozen_mark : 0), alpha[i], beta[i]};
        if (beta[i] != I{} && !frozen) excited[b].push_back(i);
      }
    });
    auto& first = parts_[0].list[0];
    for (const auto& e : excited) first.insert(first.end(), e.begin(), e.end());
    mark_borders();
    parts_[0].value[0].resize(first.size());
    parts_[0].count[0] = first.size();
    seeded_ = true;
    for (const index_t d : f.hood().deltas()) reach_ = std::max(reach_, d < 0 ? -d : d);
    // Prefetching pays only once the state no longer fits the caches (about 13 bytes a
    // neuron against 1 MiB of L2 here); below that it is pure overhead.
    prefetch_ = N >= (index_t{1} << 18);
    for (int a = 0; a < f.geometry().rank(); ++a) wraps_ = wraps_ || f.geometry().periodic(a);
  }

  const std::vector<index_t>& cycle() {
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

private:
  static constexpr std::uint8_t frozen_mark = 1, seen_mark = 2, border_mark = 4;
  // How many wavefront neurons ahead the search prefetches: at the sizes where it
  // matters a wavefront's neighbours are scattered over as many rows as the wavefront
  // is long, and each is a cache miss.
  static constexpr std::size_t ahead = 8;
  // Wavefronts shorter than this are searched by one thread: a parallel region costs
  // a few microseconds, about a thousand neurons' worth.
  static constexpr std::size_t parallel_from = 2048;

  struct cell {
    std::uint8_t mark;
    I alpha, beta;
  };

  // What one block of the search found: per slot, the neurons and their new values,
  // ascending; and the neighbours it left to the serial pass (neuron, slot).
  struct part {
    std::vector<std::vector<index_t>> list;
    std::vector<std::vector<A>> value;
    std::array<std::size_t, max_neighbours> count{};
    std::vector<std::pair<index_t, int>> left;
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
  //   apply    the new activations, and keep per slot the neurons that turned active;
  //   merge    those lists into the wavefront, ascending: within a slot the neighbour
  //            of i is i + delta (or absent at a border), ascending in i like the
  //            wavefront itself, so the lists are sorted unless a periodic axis wraps.
  template <int NN>
  const std::vector<index_t>& cycle_n() {
    const int n = NN > 0 ? NN : f_.connectivity();
    std::size_t blocks = 1;
    if (seeded_) {
      // The first cycle's neurons are listed already: evaluate them where they are.
      seeded_ = false;
      evaluate_first<NN>();
      for (int s = 1; s < n; ++s) parts_[0].count[static_cast<std::size_t>(s)] = 0;
      for (auto& dl : deferred_) dl.clear();
    } else {
      blocks = find<NN>();
    }
    apply(n, blocks);
    std::size_t total = 0;
    bool sorted = true;
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      total += counts_[us];
      if (wraps_)
        sorted = sorted && std::is_sorted(lists_[us].data(), lists_[us].data() + counts_[us]);
    }
    wave_.resize(total);
    if (sorted && n <= 8) {
      merge_lists(n, total);
    } else {
      index_t* o = wave_.data();
      for (int s = 0; s < n; ++s)
        o = std::copy_n(lists_[static_cast<std::size_t>(s)].data(),
                        counts_[static_cast<std::size_t>(s)], o);
      std::sort(wave_.begin(), wave_.end());
    }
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
          for (index_t i = base; i < base + stride; ++i) cells_[i].mark |= border_mark;
        }
    }
  }

  // i + delta clamped into the field: a prefetch address that is always valid.
  index_t clamp(index_t j) const { return std::min(std::max(j, index_t{0}), f_.size() - 1); }

  // One evaluation of neuron i against x (the activations of the cycle before): the
  // model's update with w_i in place, a neuron's weights being its own.
  template <int NN>
  A evaluate_one(index_t i, const A* x, const cell* cl, std::span<index_t> c) {
    const neighbourhood& hood = f_.hood();
    const int n = NN > 0 ? NN : hood.size();
    constexpr std::size_t slots = NN > 0 ? std::size_t{NN} : std::size_t{max_neighbours};
    const index_t* d = hood.deltas().data();
    std::array<A, slots> nx;
    if (!(cl[i].mark & border_mark)) {
      for (int s = 0; s < n; ++s) nx[static_cast<std::size_t>(s)] = x[i + d[s]];
    } else {
      const shape& sh = f_.geometry();
      sh.coords(i, c);
      gather<A>(sh, hood, f_.activation(), i, c, false, nx.data());
    }
    return M::update(x[i], f_.weights().data() + i * n,
                     std::span<const A>(nx.data(), static_cast<std::size_t>(n)), cl[i].alpha,
                     cl[i].beta);
  }

  template <int NN>
  void evaluate_first() {
    auto& pt = parts_[0];
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f_.geometry().rank()));
    const A* x = f_.activation().data();
    cell* cl = cells_;
    for (std::size_t r = 0; r < pt.count[0]; ++r) {
      const index_t i = pt.list[0][r];
      cl[i].mark |= seen_mark;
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
    // The seams, serially and in block order: claim, evaluate, then sort per slot.
    const int n = NN > 0 ? NN : f_.connectivity();
    for (auto& dl : deferred_) dl.clear();
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(f_.geometry().rank()));
    const A* x = f_.activation().data();
    cell* cl = cells_;
    for (std::size_t b = 0; b < blocks; ++b)
      for (const auto& [j, s] : parts_[b].left) {
        if (cl[j].mark & (frozen_mark | seen_mark)) continue;
        cl[j].mark |= seen_mark;
        deferred_[static_cast<std::size_t>(s)].push_back({j, evaluate_one<NN>(j, x, cl, c)});
      }
    for (int s = 0; s < n; ++s) {
      auto& dl = deferred_[static_cast<std::size_t>(s)];
      if (dl.size() > 1)
        std::sort(dl.begin(), dl.end(),
                  [](const auto& p, const auto& q) { return p.first < q.first; });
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
    const W* w = f_.weights().data();
    cell* cl = cells_;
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
        pt.left.push_back({j, s});
        return;
      }
      const std::uint8_t mj = cl[j].mark;
      if (mj & (frozen_mark | seen_mark)) return;
      cl[j].mark = static_cast<std::uint8_t>(mj | seen_mark);
      *val[us]++ = evaluate_one<NN>(j, x, cl, c);
      *out[us]++ = j;
    };
    for (std::size_t r = r0; r < r1; ++r) {
      if (pf && r + ahead < r1) {
        // What the neighbours of a wavefront neuron read: their cells and weights, and
        // the activations up to two steps away.
        const index_t ia = wave[r + ahead];
        for (int s = 0; s < n; ++s) {
          const index_t ja = clamp(ia + d[s]);
          prefetch(cl + ja);
          prefetch(w + ja * n);
          prefetch(x + clamp(ia + 2 * d[s]));
        }
      }
      const index_t i = wave[r];
      if (!(cl[i].mark & border_mark)) {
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

  // New activations into x and the marks; per slot, the neurons that turned active go
  // to lists_ in ascending order: block 0's, the seam after it, block 1's, ... Slots
  // touch disjoint neurons, so after a parallel search they are applied in parallel
  // too: each thread then finds part of its data in its own cache.
  void apply(int n, std::size_t blocks) {
    std::size_t found = 0;
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      std::size_t need = deferred_[us].size();
      for (std::size_t b = 0; b < blocks; ++b) need += parts_[b].count[us];
      found += need;
      if (lists_[us].size() < need) lists_[us].resize(need);
    }
    evaluated_ = static_cast<index_t>(found);
    if (blocks > 1) {
      const std::size_t groups = std::min(parts_.size(), static_cast<std::size_t>(n));
      ctx_.for_each_block(groups, [&](std::size_t g) {
        for (std::size_t s = g; s < static_cast<std::size_t>(n); s += groups) apply_slot(s, blocks);
      });
    } else {
      for (std::size_t s = 0; s < static_cast<std::size_t>(n); ++s) apply_slot(s, blocks);
    }
  }

  void apply_slot(std::size_t us, std::size_t blocks) {
    A* xs = f_.activation().data();
    cell* cl = cells_;
    index_t* out = lists_[us].data();
    std::size_t k = 0;
    auto one = [&](index_t j, A xn) {
      const A xo = xs[j];
      xs[j] = xn;
      const std::uint8_t mj = static_cast<std::uint8_t>(cl[j].mark & ~seen_mark);
      cl[j].mark = static_cast<std::uint8_t>(mj | (M::frozen(xn, cl[j].alpha) ? frozen_mark : 0));
      out[k] = j;
      k += (!M::is_active(xo) && M::is_active(xn)) ? 1 : 0;
    };
    const auto& dl = deferred_[us];
    std::size_t q = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
      const part& pt = parts_[b];
      const index_t* list = pt.list[us].data();
      const A* xv = pt.value[us].data();
      for (std::size_t r = 0; r < pt.count[us]; ++r) one(list[r], xv[r]);
      // The seam after block b ends where block b + 1's own stretch begins.
      const index_t seam_end =
          b + 1 < blocks ? bounds_[b + 1] + reach_ : std::numeric_limits<index_t>::max();
      for (; q < dl.size() && dl[q].first < seam_end; ++q) one(dl[q].first, dl[q].second);
    }
    counts_[us] = k;
  }

  // n <= 8 sorted, disjoint lists (their first counts_[s] entries) into wave_, merged
  // pairwise: each element takes part in log2(n) merges.
  void merge_lists(int n, std::size_t total) {
    std::array<const index_t*, 8> lo{}, hi{};
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      lo[us] = lists_[us].data();
      hi[us] = lo[us] + counts_[us];
    }
    if (n == 1) {
      std::copy(lo[0], hi[0], wave_.begin());
      return;
    }
    if (spare_.size() < total) spare_.resize(total);
    // Levels alternate between wave_ and spare_, arranged so that the last writes wave_.
    int levels = 0;
    for (int k = n; k > 1; k = (k + 1) / 2) ++levels;
    index_t* bufs[2] = {wave_.data(), spare_.data()};
    int target = (levels % 2 == 1) ? 0 : 1;
    int k = n;
    while (k > 1) {
      // Each pair's output starts after the pairs before it, so the merges of a level
      // are independent: in parallel once the wavefront is long.
      const int pairs = (k + 1) / 2;
      std::array<index_t*, 8> at{};
      index_t* o = bufs[target];
      for (int r = 0; r < pairs; ++r) {
        const auto us = static_cast<std::size_t>(2 * r);
        at[static_cast<std::size_t>(r)] = o;
        o += (hi[us] - lo[us]) + (2 * r + 1 < k ? hi[us + 1] - lo[us + 1] : 0);
      }
      auto merge_pair = [&](std::size_t r) {
        const std::size_t us = 2 * r;
        if (static_cast<int>(us) + 1 < k)
          merge_branchless(lo[us], hi[us], lo[us + 1], hi[us + 1], at[r]);
        else
          std::copy(lo[us], hi[us], at[r]);
      };
      if (pairs > 1 && parts_.size() > 1 && total >= parallel_from)
        ctx_.for_each_block(static_cast<std::size_t>(pairs), merge_pair);
      else
        for (int r = 0; r < pairs; ++r) merge_pair(static_cast<std::size_t>(r));
      for (int r = 0; r < pairs; ++r) {
        const auto ur = static_cast<std::size_t>(r);
        lo[ur] = at[ur];
        hi[ur] = r + 1 < pairs ? at[ur + 1] : o;
      }
      k = pairs;
      target ^= 1;
    }
  }

  field<M>& f_;
  const execution_context& ctx_;
  byte_buffer cell_memory_;
  cell* cells_ = nullptr; ///< N cells in cell_memory_
  std::vector<part> parts_;
  std::vector<std::vector<std::pair<index_t, A>>> deferred_; ///< per slot, evaluated
  std::vector<index_t> bounds_;     ///< per block: the index its wavefront stretch starts at
  std::vector<std::size_t> starts_; ///< per block: its first wavefront position
  std::vector<std::vector<index_t>> lists_; ///< per slot: turned active, ascending
  std::array<std::size_t, max_neighbours> counts_{};
  std::vector<index_t> spare_;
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
  if (opt.mode == stepper_mode::sweep) {
    detail::sweep_stepper<M> s(f, ctx, opt.kernel);
    return detail::drive(s, active, opt);
  }
  if constexpr (wavefront_local_model<M>) {
    detail::event_stepper<M> s(f, ctx);
    return detail::drive(s, active, opt);
  } else {
    throw input_error("the event stepper needs a wavefront-local neuron model");
  }
}

} // namespace wenn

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
#include "wenn/engine/execution.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/recorder.hpp"

#include <algorithm>
#include <array>
#include <functional>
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
            k += static_cast<std::size_t>(!M::is_active(xo[q]) & M::is_active(xn[q]));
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
  std::vector<A> next_;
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

  event_stepper(field<M>& f, const execution_context& ctx) : f_(f), ctx_(ctx) {
    const index_t N = f.size();
    const A* x = f.activation().data();
    const auto* alpha = f.inhibitory().data();
    const auto* beta = f.excitatory().data();
    // One byte per neuron holds all the stepper asks of a neighbour, so the candidate
    // search loads one byte per neighbour: frozen (M::frozen, kept up to date as neurons
    // change), "already a candidate this cycle", and "on a border or a wrap" (its
    // neighbours are not i + delta; precomputed so no candidate needs a division).
    marks_.assign(static_cast<std::size_t>(N), 0);
    mark_borders();
    std::uint8_t* mk = marks_.data();
    for (index_t i = 0; i < N; ++i)
      mk[i] = static_cast<std::uint8_t>(mk[i] | (M::frozen(x[i], alpha[i]) ? frozen_mark : 0));
    // First cycle: only excited inactive neurons can change (wavefront_local_model).
    for (index_t i = 0; i < N; ++i)
      if (beta[i] != typename M::input_type{} && !(mk[i] & frozen_mark)) candidates_.push_back(i);
    lists_.resize(static_cast<std::size_t>(f.connectivity()));
    // Prefetching pays only once the state no longer fits the caches (about 10 bytes a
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
  // How many candidates ahead the evaluation and the search prefetch: at the sizes
  // where it matters a wavefront's neighbours are scattered over as many rows as the
  // wavefront is long, and each is a cache miss.
  static constexpr std::size_t ahead = 16;

  template <int NN>
  const std::vector<index_t>& cycle_n() {
    A* xs = f_.activation().data();
    const std::size_t m = candidates_.size();
    evaluated_ = static_cast<index_t>(m);
    if (next_x_.size() < m) next_x_.resize(m);

    // Evaluate every candidate against the old activations into next_x_; big lists in
    // parallel blocks. Each candidate is evaluated once, by one block, so the outcome
    // does not depend on the split.
    const std::size_t blocks =
        m < 4096 ? 1
                 : std::min<std::size_t>(static_cast<std::size_t>(ctx_.threads()) * 2, m / 2048);
    if (blocks <= 1) {
      evaluate<NN>(0, m);
    } else {
      const std::size_t per = (m + blocks - 1) / blocks;
      ctx_.for_each_block(
          blocks, [&](std::size_t b) { evaluate<NN>(b * per, std::min(m, (b + 1) * per)); });
    }

    // Apply: candidates are ascending, so the wavefront comes out in the sweep's order.
    if (wave_.size() < m) wave_.resize(m);
    std::size_t k = 0;
    const auto* alpha = f_.inhibitory().data();
    std::uint8_t* mk = marks_.data();
    for (std::size_t q = 0; q < m; ++q) {
      const index_t i = candidates_[q];
      const A xo = xs[i], xn = next_x_[q];
      if (xn == xo) continue;
      xs[i] = xn;
      if (M::frozen(xn, alpha[i])) mk[i] |= frozen_mark;
      wave_[k] = i;
      k += (!M::is_active(xo) && M::is_active(xn)) ? 1 : 0;
    }
    wave_.resize(k);
    next_candidates<NN>();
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
          std::fill_n(marks_.begin() + base, stride, border_mark);
        }
    }
  }

  // i + delta clamped into the field: a prefetch address that is always valid.
  index_t clamp(index_t j) const { return std::min(std::max(j, index_t{0}), f_.size() - 1); }

  // Candidates [b, e) into next_x_; weights updated in place (no two blocks share a
  // neuron). Clears each candidate's seen mark for the next search: its byte is read
  // here anyway. NN > 0: n == NN.
  template <int NN>
  void evaluate(std::size_t b, std::size_t e) {
    const shape& sh = f_.geometry();
    const neighbourhood& hood = f_.hood();
    const int n = NN > 0 ? NN : hood.size();
    constexpr std::size_t slots = NN > 0 ? std::size_t{NN} : std::size_t{max_neighbours};
    const std::span<const A> xspan = f_.activation();
    const A* x = xspan.data();
    const index_t* d = hood.deltas().data();
    const auto* alpha = f_.inhibitory().data();
    const auto* beta = f_.excitatory().data();
    W* const w = f_.weights().data();
    std::uint8_t* mk = marks_.data();
    const index_t* cand = candidates_.data();
    A* out = next_x_.data();
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
    std::array<A, slots> nx{};
    const bool pf = prefetch_;
    for (std::size_t q = b; q < e; ++q) {
      if (pf && q + ahead < e) {
        const index_t j = cand[q + ahead];
        for (int s = 0; s < n; ++s) prefetch(x + clamp(j + d[s]));
        prefetch(w + j * n);
        prefetch(alpha + j);
        prefetch(beta + j);
      }
      const index_t i = cand[q];
      const std::uint8_t mi = mk[i];
      mk[i] = static_cast<std::uint8_t>(mi & ~seen_mark);
      if (!(mi & border_mark)) {
        for (int s = 0; s < n; ++s) nx[static_cast<std::size_t>(s)] = x[i + d[s]];
      } else {
        sh.coords(i, c);
        gather<A>(sh, hood, xspan, i, c, false, nx.data());
      }
      // w_i in place: a neuron's weights are its own, no other neuron reads them.
      out[q] =
          M::update(x[i], w + i * n, std::span<const A>(nx.data(), static_cast<std::size_t>(n)),
                    alpha[i], beta[i]);
    }
  }

  // Candidates of the next cycle: the neighbours of this wavefront that are neither
  // frozen nor listed already, each once, ascending so that the wavefront comes out in
  // the sweep's order. One pass over the wavefront fills one list per slot: within a
  // slot, the neighbour of i is i + delta (or absent at a border), ascending in i, so
  // the lists are sorted unless a periodic axis wraps, and a merge replaces a sort.
  template <int NN>
  void next_candidates() {
    const shape& sh = f_.geometry();
    const neighbourhood& hood = f_.hood();
    const int n = NN > 0 ? NN : hood.size();
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
    const index_t* d = hood.deltas().data();
    const std::size_t m = wave_.size();
    const index_t* wave = wave_.data();
    std::uint8_t* mk = marks_.data();
    const bool pf = prefetch_;
    constexpr std::size_t slots = NN > 0 ? std::size_t{NN} : std::size_t{max_neighbours};
    std::array<index_t*, slots> out{};
    for (int s = 0; s < n; ++s) {
      auto& list = lists_[static_cast<std::size_t>(s)];
      if (list.size() < m) list.resize(m);
      out[static_cast<std::size_t>(s)] = list.data();
    }
    for (std::size_t r = 0; r < m; ++r) {
      if (pf && r + ahead < m) {
        const index_t ia = wave[r + ahead];
        for (int s = 0; s < n; ++s) prefetch(mk + clamp(ia + d[s]));
      }
      const index_t i = wave[r];
      if (!(mk[i] & border_mark)) {
        for (int s = 0; s < n; ++s) {
          const index_t j = i + d[s];
          // Branch-free: whether a neighbour is new is as unpredictable as the obstacles.
          const std::uint8_t mj = mk[j];
          const bool fresh = !(mj & (frozen_mark | seen_mark));
          mk[j] = static_cast<std::uint8_t>(mj | (fresh ? seen_mark : 0));
          auto& o = out[static_cast<std::size_t>(s)];
          *o = j;
          o += fresh ? 1 : 0;
        }
      } else {
        sh.coords(i, c);
        for (int s = 0; s < n; ++s) {
          const index_t j = hood.neighbour(sh, c, s);
          if (j < 0 || (mk[j] & (frozen_mark | seen_mark))) continue;
          mk[j] |= seen_mark;
          *out[static_cast<std::size_t>(s)]++ = j;
        }
      }
    }
    std::size_t total = 0;
    bool sorted = true;
    for (int s = 0; s < n; ++s) {
      const auto us = static_cast<std::size_t>(s);
      counts_[us] = static_cast<std::size_t>(out[us] - lists_[us].data());
      total += counts_[us];
      if (wraps_) sorted = sorted && std::is_sorted(lists_[us].data(), out[us]);
    }
    candidates_.resize(total);
    if (sorted && n <= 8) {
      merge_lists(n, total);
    } else {
      index_t* o = candidates_.data();
      for (int s = 0; s < n; ++s)
        o = std::copy_n(lists_[static_cast<std::size_t>(s)].data(),
                        counts_[static_cast<std::size_t>(s)], o);
      std::sort(candidates_.begin(), candidates_.end());
    }
  }

  // n <= 8 sorted, disjoint lists (their first counts_[s] entries) into candidates_,
  // merged pairwise: each element takes part in log2(n) merges.
  void merge_lists(int n, std::size_t total) {
    // Ranges into two ping-pong buffers; level 0 reads the lists themselves.
    std::array<const index_t*, 8> lo{}, hi{};
    for (int s = 0; s < n; ++s) {
      lo[static_cast<std::size_t>(s)] = lists_[static_cast<std::size_t>(s)].data();
      hi[static_cast<std::size_t>(s)] =
          lo[static_cast<std::size_t>(s)] + counts_[static_cast<std::size_t>(s)];
    }
    if (n == 1) {
      std::copy(lo[0], hi[0], candidates_.begin());
      return;
    }
    if (spare_.size() < total) spare_.resize(total);
    // The last level writes candidates_; levels alternate so that holds.
    int levels = 0;
    for (int k = n; k > 1; k = (k + 1) / 2) ++levels;
    index_t* bufs[2] = {candidates_.data(), spare_.data()};
    int target = (levels % 2 == 1) ? 0 : 1;
    int k = n;
    while (k > 1) {
      index_t* out = bufs[target];
      int r = 0;
      for (int s = 0; s < k; s += 2) {
        const auto us = static_cast<std::size_t>(s);
        index_t* begin = out;
        if (s + 1 < k)
          out = merge_branchless(lo[us], hi[us], lo[us + 1], hi[us + 1], out);
        else
          out = std::copy(lo[us], hi[us], out);
        lo[static_cast<std::size_t>(r)] = begin;
        hi[static_cast<std::size_t>(r)] = out;
        ++r;
      }
      k = r;
      target ^= 1;
    }
  }

  field<M>& f_;
  const execution_context& ctx_;
  std::vector<std::uint8_t> marks_;
  std::vector<index_t> candidates_;
  std::vector<A> next_x_;
  std::vector<std::vector<index_t>> lists_;
  std::array<std::size_t, max_neighbours> counts_{};
  std::vector<index_t> spare_;
  std::vector<index_t> wave_;
  index_t evaluated_ = 0;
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
  index_t active = 0;
  for (const auto& v : f.activation()) active += M::is_active(v) ? 1 : 0;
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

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

/// One neuron through the model's scalar update: its weights are gathered from the
/// slot planes and written back, so models see w_i as n contiguous values.
template <neuron_model M>
inline typename M::activation_type update_one(field<M>& f,
                                              std::span<const typename M::activation_type> x,
                                              index_t i, const typename M::activation_type* nx) {
  using W = typename M::weight_type;
  const int n = f.connectivity();
  std::array<W, max_neighbours> w; // only n are used: no need to clear them
  for (int s = 0; s < n; ++s) w[static_cast<std::size_t>(s)] = f.weight_plane(s)[i];
  const auto ui = static_cast<std::size_t>(i);
  const auto xn =
      M::update(x[ui], w.data(),
                std::span<const typename M::activation_type>(nx, static_cast<std::size_t>(n)),
                f.inhibitory()[ui], f.excitatory()[ui]);
  // Written back only where they changed: in a wave, one slot of the one neuron that
  // turns active.
  for (int s = 0; s < n; ++s)
    if (f.weight_plane(s)[i] != w[static_cast<std::size_t>(s)])
      f.weight_plane(s)[i] = w[static_cast<std::size_t>(s)];
  return xn;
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
    for (int s = 0; s < f.connectivity(); ++s) planes_.push_back(f.weight_plane(s));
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
            M::update_run(x.data(), next_.data(), planes_.data(), hood.deltas().data(), hood.size(),
                          f_.inhibitory().data(), f_.excitatory().data(), i, run_len);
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
  std::vector<W*> planes_;
  bool use_kernel_ = false;
};

template <wavefront_local_model M>
class event_stepper {
public:
  using A = typename M::activation_type;

  event_stepper(field<M>& f, const execution_context& ctx) : f_(f), ctx_(ctx) {
    // One byte per neuron holds both marks the candidate search reads, so it costs one
    // load per neighbour: frozen (M::frozen, kept up to date as neurons change) and
    // "already a candidate this cycle".
    marks_.resize(static_cast<std::size_t>(f.size()));
    for (index_t i = 0; i < f.size(); ++i)
      marks_[static_cast<std::size_t>(i)] = M::frozen(f.activation()[static_cast<std::size_t>(i)],
                                                      f.inhibitory()[static_cast<std::size_t>(i)])
                                                ? frozen_mark
                                                : 0;
    lists_.resize(static_cast<std::size_t>(f.connectivity()));
    merged_.resize(lists_.size());
    // First cycle: only excited inactive neurons can change (wavefront_local_model).
    const auto beta = f.excitatory();
    const auto x = f.activation();
    for (index_t i = 0; i < f.size(); ++i)
      if (beta[static_cast<std::size_t>(i)] != typename M::input_type{} &&
          !M::frozen(x[static_cast<std::size_t>(i)], f.inhibitory()[static_cast<std::size_t>(i)]))
        candidates_.push_back(i);
  }

  const std::vector<index_t>& cycle() {
    const shape& sh = f_.geometry();
    const neighbourhood& hood = f_.hood();
    const int n = hood.size();
    const auto xs = f_.activation();
    const std::span<const A> x = xs;
    evaluated_ = static_cast<index_t>(candidates_.size());

    // Evaluate every candidate against the old activations; big lists in parallel
    // blocks whose results are concatenated in order, so the outcome is the same.
    const std::size_t m = candidates_.size();
    const std::size_t blocks =
        m < 8192 ? 1
                 : std::min<std::size_t>(static_cast<std::size_t>(ctx_.threads()) * 4, m / 2048);
    if (pending_.size() < blocks) pending_.resize(blocks);
    const std::size_t per = (m + blocks - 1) / std::max<std::size_t>(blocks, 1);
    ctx_.for_each_block(blocks, [&](std::size_t b) {
      auto& out = pending_[b];
      out.clear();
      std::array<index_t, max_rank> cbuf{};
      const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
      std::array<A, max_neighbours> nx{};
      const std::size_t e = std::min(m, (b + 1) * per);
      for (std::size_t q = b * per; q < e; ++q) {
        const index_t i = candidates_[q];
        sh.coords(i, c);
        const bool interior = hood.interior(sh, c);
        gather<A>(sh, hood, x, i, c, interior, nx.data());
        const A xo = x[static_cast<std::size_t>(i)];
        const A xn = update_one<M>(f_, x, i, nx.data());
        if (xn != xo) out.push_back({i, xn, !M::is_active(xo) && M::is_active(xn), interior});
      }
    });

    wave_.clear();
    interior_.clear();
    for (std::size_t b = 0; b < blocks; ++b)
      for (const auto& ch : pending_[b]) {
        xs[static_cast<std::size_t>(ch.i)] = ch.x;
        if (M::frozen(ch.x, f_.inhibitory()[static_cast<std::size_t>(ch.i)]))
          marks_[static_cast<std::size_t>(ch.i)] = frozen_mark;
        if (ch.turned_active) {
          wave_.push_back(ch.i);
          interior_.push_back(ch.interior);
        }
      }
    next_candidates(sh, hood, n);
    return wave_;
  }

  index_t updates_per_cycle() const { return evaluated_; }

private:
  // Candidates of the next cycle: the inactive neighbours of this wavefront, each once,
  // ascending so that the wavefront comes out in the sweep's order. Collected slot by
  // slot: within a slot, i + delta is ascending in i wherever no wrap intervenes, so the
  // per-slot lists are usually sorted already and a merge replaces a sort.
  void next_candidates(const shape& sh, const neighbourhood& hood, int n) {
    // interior_[k] came with wave_[k] from its evaluation: no second division.
    std::array<index_t, max_rank> cbuf{};
    const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
    const auto d = hood.deltas();
    bool sorted = true;
    for (int s = 0; s < n; ++s) {
      auto& list = lists_[static_cast<std::size_t>(s)];
      list.clear();
      for (std::size_t k = 0; k < wave_.size(); ++k) {
        const index_t i = wave_[k];
        index_t j;
        if (interior_[k]) {
          j = i + d[static_cast<std::size_t>(s)];
        } else {
          sh.coords(i, c);
          j = hood.neighbour(sh, c, s);
          if (j < 0) continue;
        }
        const auto uj = static_cast<std::size_t>(j);
        if (marks_[uj] != 0) continue; // frozen, or listed already
        marks_[uj] = seen_mark;
        if (!list.empty() && j < list.back()) sorted = false;
        list.push_back(j);
      }
    }
    candidates_.clear();
    for (const auto& list : lists_)
      for (const index_t j : list) marks_[static_cast<std::size_t>(j)] = 0;
    if (sorted && n <= 8) {
      merge_lists();
    } else {
      for (const auto& list : lists_)
        candidates_.insert(candidates_.end(), list.begin(), list.end());
      std::sort(candidates_.begin(), candidates_.end());
    }
  }

  // n sorted, disjoint lists into one ascending list, merged pairwise (each element
  // takes part in log2(n) merges).
  void merge_lists() {
    std::size_t k = lists_.size();
    for (std::size_t s = 0; s < k; ++s) merged_[s] = std::move(lists_[s]);
    while (k > 1) {
      const std::size_t half = (k + 1) / 2;
      // Lists 2s and 2s+1 merge into spare_, which then becomes list s.
      for (std::size_t s = 0; s < k / 2; ++s) {
        spare_.resize(merged_[2 * s].size() + merged_[2 * s + 1].size());
        std::merge(merged_[2 * s].begin(), merged_[2 * s].end(), merged_[2 * s + 1].begin(),
                   merged_[2 * s + 1].end(), spare_.begin());
        std::swap(merged_[2 * s], spare_);
        std::swap(merged_[s], merged_[2 * s]);
      }
      if (k % 2) std::swap(merged_[k / 2], merged_[k - 1]);
      k = half;
    }
    candidates_.swap(merged_[0]);
    // Give the lists their buffers back for the next cycle.
    for (std::size_t s = 0; s < lists_.size(); ++s) std::swap(lists_[s], merged_[s]);
  }

  struct change {
    index_t i;
    A x;
    bool turned_active;
    bool interior;
  };
  field<M>& f_;
  const execution_context& ctx_;
  static constexpr std::uint8_t frozen_mark = 1, seen_mark = 2;
  std::vector<std::uint8_t> marks_;
  std::vector<index_t> candidates_;
  std::vector<std::vector<index_t>> lists_, merged_;
  std::vector<index_t> spare_;
  std::vector<std::uint8_t> interior_;
  std::vector<std::vector<change>> pending_;
  std::vector<index_t> wave_;
  index_t evaluated_ = 0;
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

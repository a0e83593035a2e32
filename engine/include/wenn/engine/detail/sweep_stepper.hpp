#pragma once
// The sweep stepper: every neuron in every cycle, in parallel, double-buffered (the
// literal neural-network emulation of section 3.3, O(N x C)). The result does not depend
// on the thread count: each neuron sees only the activations of the cycle before.
#include "wenn/engine/detail/field_walk.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/neuron_model.hpp"
#include "wenn/engine/slab.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

namespace wenn::detail {

/// Whether every axis but the last keeps coords c away from the border.
inline bool outer_interior(const shape& sh, std::span<const index_t> c) {
  for (int a = 0; a + 1 < sh.rank(); ++a)
    if (!interior_coordinate(c[static_cast<std::size_t>(a)], sh.dim(a))) return false;
  return true;
}

/// One neuron through the model's scalar update; its weights are updated in place.
template <neuron_model M>
inline typename M::activation_type update_one(field<M>& f,
                                              std::span<const typename M::activation_type> x,
                                              index_t i, const typename M::activation_type* nx) {
  const auto ui = static_cast<std::size_t>(i);
  return update_neuron(
      f, i, x[ui],
      std::span<const typename M::activation_type>(nx, static_cast<std::size_t>(f.connectivity())),
      f.inhibitory()[ui], f.excitatory()[ui]);
}

/// The model's run kernel over neurons [i, i + len) with the field's weights in their
/// layout; throws logic_error where a one-hot model's kernel broke the promise.
template <run_kernel_model M>
inline void run_kernel(field<M>& f, const typename M::activation_type* x,
                       typename M::activation_type* y, index_t i, index_t len) {
  const auto* d = f.hood().deltas().data();
  const int n = f.hood().size();
  const auto* a = f.inhibitory().data();
  const auto* b = f.excitatory().data();
  if constexpr (field<M>::one_hot) {
    const bool kept =
        f.connection_width() == 1
            ? M::update_run(x, y, f.template connections<std::uint8_t>().data(), d, n, a, b, i, len)
            : M::update_run(x, y, f.template connections<std::uint16_t>().data(), d, n, a, b, i,
                            len);
    if (!kept)
      throw logic_error("a one-hot model's run kernel left more than one weight, or one other "
                        "than 1, non-zero");
  } else {
    M::update_run(x, y, f.weights().data(), d, n, a, b, i, len);
  }
}

/// J: the type a block's list of the neurons that turned active holds them in,
/// std::uint32_t where the field has fewer than 2^32 neurons (run() chooses): at high rank
/// the longest wavefront is a few per cent of the field, and its lists are most of what
/// the sweep holds beside its two activation arrays (bench/README.md, "Bytes per neuron").
template <neuron_model M, class J = index_t>
class sweep_stepper {
  static_assert(std::is_integral_v<J> && sizeof(J) <= sizeof(index_t));

public:
  using A = typename M::activation_type;

  /// allow_kernel: use the model's run kernel where it has one that fits (else the
  /// scalar update everywhere). own: the neurons to evaluate (all, unless the field is
  /// one slab of a larger one: slab.hpp); the others change only through inject().
  sweep_stepper(field<M>& f, const execution_context& ctx, bool allow_kernel, owned_range own = {})
      : f_(f), ctx_(ctx), lo_(own.lo), hi_(own.hi < 0 ? f.size() : own.hi) {
    next_.resize(static_cast<std::size_t>(f.size()));
    // Neurons outside the range are never evaluated: both buffers hold their activations.
    const auto x = f.activation();
    std::copy(x.begin(), x.begin() + lo_, next_.begin());
    std::copy(x.begin() + hi_, x.end(), next_.begin() + hi_);
    const index_t len = hi_ - lo_;
    // A few blocks per thread balance the borders' slower path; the split does not
    // change the result, only who computes it.
    const index_t target = std::max<index_t>(4096, len / (ctx.threads() * 8));
    blocks_ = static_cast<std::size_t>(std::max<index_t>(1, (len + target - 1) / target));
    block_len_ = (len + static_cast<index_t>(blocks_) - 1) / static_cast<index_t>(blocks_);
    found_.resize(blocks_);
    updates_.resize(blocks_);
    // The kernel's narrower arithmetic is exact up to a bound on the activations, which
    // are those of the whole field.
    const index_t neurons = own.whole_neurons < 0 ? f.size() : own.whole_neurons;
    if constexpr (run_kernel_model<M>)
      use_kernel_ = allow_kernel && M::run_kernel_fits(f.connectivity(), neurons);
  }

  /// Sets the activations of neurons outside the owned range (a slab's halo, from the
  /// process that owns them), in both buffers.
  void inject(std::span<const index_t> local, std::span<const A> xs) {
    auto x = f_.activation();
    for (std::size_t q = 0; q < local.size(); ++q) {
      const auto u = static_cast<std::size_t>(local[q]);
      x[u] = xs[q];
      next_[u] = xs[q];
    }
  }

  /// One cycle; returns the neurons that turned active, ascending.
  const std::vector<index_t>& cycle() {
    const shape& sh = f_.grid_shape();
    const neighbourhood& hood = f_.hood();
    const std::span<const A> x = f_.activation();
    const int last = sh.rank() - 1;
    const index_t len = sh.dim(last);

    ctx_.for_each_block(blocks_, [&](std::size_t b) {
      const index_t i0 = lo_ + static_cast<index_t>(b) * block_len_;
      const index_t i1 = std::min(hi_, i0 + block_len_);
      auto& found = found_[b];
      found.clear();
      updates_[b] = 0;
      std::array<index_t, max_rank> cbuf{};
      const std::span<index_t> c(cbuf.data(), static_cast<std::size_t>(sh.rank()));
      std::array<A, max_neighbours> nx{};
      if (i0 >= i1) return;
      sh.coords(i0, c);
      bool outer = outer_interior(sh, c);
      index_t updated = 0; // counted, not assumed: the updates this block made
      for (index_t i = i0; i < i1;) {
        const index_t p = c[static_cast<std::size_t>(last)];
        const bool interior = outer && interior_coordinate(p, len);
        if (interior && use_kernel_) {
          // The interior of a row in one call of the model's run kernel.
          const index_t run_len = std::min(i1 - i, len - 1 - p);
          if constexpr (run_kernel_model<M>) run_kernel(f_, x.data(), next_.data(), i, run_len);
          // Newly active neurons, appended without a branch: a random field makes
          // "turned active" unpredictable, and locals keep the loop free of reloads.
          const std::size_t at = found.size();
          found.resize(at + static_cast<std::size_t>(run_len));
          J* out = found.data() + at;
          const A* xo = x.data();
          const A* xn = next_.data();
          std::size_t k = 0;
          for (index_t q = i; q < i + run_len; ++q) {
            out[k] = static_cast<J>(q);
            k += static_cast<std::size_t>(int{!M::is_active(xo[q])} & int{M::is_active(xn[q])});
          }
          found.resize(at + k);
          updated += run_len;
          i += run_len;
          c[static_cast<std::size_t>(last)] += run_len; // stays <= len - 2: no carry
          continue;
        }
        gather<A>(sh, hood, x, i, c, interior, nx.data());
        const A xo = x[static_cast<std::size_t>(i)];
        const A xn = update_one<M>(f_, x, i, nx.data());
        next_[static_cast<std::size_t>(i)] = xn;
        if (!M::is_active(xo) && M::is_active(xn)) found.push_back(static_cast<J>(i));
        ++updated;
        ++i;
        // Step the coordinates to i (C order).
        int a = last;
        while (a >= 0 && ++c[static_cast<std::size_t>(a)] == sh.dim(a))
          c[static_cast<std::size_t>(a--)] = 0;
        if (a < last) outer = outer_interior(sh, c);
      }
      updates_[b] = updated;
    });
    f_.swap_activation(next_);
    std::size_t total = 0;
    for (const auto& fb : found_) total += fb.size();
    if (total > wave_.capacity()) {
      // Exactly as long as the longest wavefront so far, the old one freed first.
      std::vector<index_t>().swap(wave_);
      wave_.reserve(total);
    }
    wave_.resize(total);
    index_t* o = wave_.data();
    for (const auto& fb : found_) o = std::copy(fb.begin(), fb.end(), o);
    return wave_;
  }

  /// The model updates the last cycle made, as counted by its blocks.
  index_t updates_per_cycle() const {
    index_t n = 0;
    for (const index_t u : updates_) n += u;
    return n;
  }

private:
  field<M>& f_;
  const execution_context& ctx_;
  index_t lo_ = 0, hi_ = 0; ///< the owned range
  field_array<A> next_;
  std::size_t blocks_ = 1;
  index_t block_len_ = 0;
  std::vector<std::vector<J>> found_;
  std::vector<index_t> updates_; ///< per block: the updates of the last cycle
  std::vector<index_t> wave_;
  bool use_kernel_ = false;
};

} // namespace wenn::detail
